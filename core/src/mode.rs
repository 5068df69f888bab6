//! Predicted modes: trajectory hypotheses with probabilities, from the kinematic predictor or
//! an external prediction ECU (same types for both).

use crate::capacity::{MAX_MODES, MAX_PATH_POINTS};
use crate::geometry::Vec2;

/// A predicted path: a polyline in the ego frame starting at the object's position.
pub type Path = heapless::Vec<Vec2, MAX_PATH_POINTS>;

/// One predicted mode: a path and its probability.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Mode {
    /// Probability of this mode, 0…1. The modes of one object are normalised to sum to 1.
    pub probability: f32,
    /// The path.
    pub path: Path,
}

/// The modes of one object.
pub type Modes = heapless::Vec<Mode, MAX_MODES>;
