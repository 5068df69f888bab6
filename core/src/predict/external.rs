//! Modes supplied by an external prediction ECU: validated and normalised into the same
//! [`Modes`] type the kinematic predictor fills, with a fallback to kinematic modes.

use crate::mode::Modes;
use crate::object::Object;
use crate::predict::context::EgoContext;
use crate::predict::error::PredictError;
use crate::predict::kinematic::KinematicPredictor;
use crate::predict::limits::MAX_COORD;

/// Checks supplied modes and normalises their probabilities to sum to 1, in place.
///
/// Rejects an empty set, an empty path, a non-finite point or one beyond
/// [`MAX_COORD`](crate::predict::limits::MAX_COORD), a NaN, infinite or negative probability,
/// and a set whose probabilities are all zero. On error `modes` is left exactly as given.
/// Zero-probability modes are kept (they contribute nothing to the field).
pub fn validate_modes(modes: &mut Modes) -> Result<(), PredictError> {
    if modes.is_empty() {
        return Err(PredictError::NoModes);
    }
    let mut largest = 0.0f32;
    for (i, m) in modes.iter().enumerate() {
        // Modes ≤ 6 and points ≤ 16, so the indices fit u8.
        let mode = i as u8;
        if m.path.is_empty() {
            return Err(PredictError::EmptyPath { mode });
        }
        for (j, p) in m.path.iter().enumerate() {
            let ok =
                p.is_finite() && libm::fabsf(p.x) <= MAX_COORD && libm::fabsf(p.y) <= MAX_COORD;
            if !ok {
                return Err(PredictError::InvalidPoint {
                    mode,
                    point: j as u8,
                });
            }
        }
        let p = m.probability;
        if !(p.is_finite() && p >= 0.0) {
            return Err(PredictError::InvalidProbability { mode });
        }
        largest = largest.max(p);
    }
    if largest <= 0.0 {
        return Err(PredictError::ZeroProbabilities);
    }
    // Dividing by the largest first keeps the sum within 1…6, so it cannot overflow even for
    // probabilities near f32::MAX, nor vanish for subnormal ones (whose reciprocal would be
    // infinite). Divisions rather than a reciprocal: exact for equal weights, and only six.
    let sum: f32 = modes.iter().map(|m| m.probability / largest).sum();
    for m in modes.iter_mut() {
        m.probability = m.probability / largest / sum;
    }
    Ok(())
}

/// Where an object's modes came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ModeSource {
    /// The supplied modes passed [`validate_modes`].
    Supplied,
    /// No modes were supplied; kinematic modes were generated.
    Kinematic,
    /// The supplied modes were rejected for the given reason (count and report it);
    /// kinematic modes were generated instead.
    Fallback(PredictError),
}

/// `out` gets the `supplied` modes when they validate, otherwise the kinematic modes of
/// `object`. Errs only when the kinematic prediction itself fails (bad object or ego), in
/// which case `out` is empty.
pub fn supplied_or_kinematic(
    kinematic: &KinematicPredictor,
    object: &Object,
    ego: &EgoContext,
    supplied: Option<&Modes>,
    out: &mut Modes,
) -> Result<ModeSource, PredictError> {
    let rejected = match supplied {
        Some(modes) => {
            out.clone_from(modes);
            match validate_modes(out) {
                Ok(()) => return Ok(ModeSource::Supplied),
                Err(e) => Some(e),
            }
        }
        None => None,
    };
    let mut kinds = crate::predict::ModeKinds::new();
    kinematic.predict_with_kinds(object, ego, out, &mut kinds)?;
    Ok(match rejected {
        Some(e) => ModeSource::Fallback(e),
        None => ModeSource::Kinematic,
    })
}
