//! What the predictor needs to know about the ego each cycle.

use crate::ego::{Direction, EgoMotion, VehicleParams};
use crate::geometry::Vec2;
use crate::predict::error::{PredictError, Quantity};
use crate::predict::limits;

/// Below this speed the yaw rate says nothing reliable about the path curvature (κ = ω / v
/// divides by a number that is mostly sensor noise), so the path is taken as straight. 1 m/s is
/// below the 10 km/h where FCW starts to operate (FMVSS 127), so no warning decision depends on
/// the curvature found below it.
pub const MIN_SPEED_FOR_CURVATURE: f32 = 1.0;

/// The ego state the predictor uses: ground speed, acceleration, yaw rate and the curvature of
/// the ego's predicted path (which the kinematic predictor also takes as the road's curvature).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoContext {
    /// Ground speed along the ego x axis, m/s, negative when reversing.
    pub speed: f32,
    /// Longitudinal acceleration, m/s²; 0 when the vehicle does not provide it.
    pub accel: f32,
    /// Yaw rate, rad/s, positive turning left.
    pub yaw_rate: f32,
    /// Curvature κ of the ego's predicted path at the ego, 1/m, positive turning left:
    /// tan(δ)/L with a steering angle, ω/v without.
    pub curvature: f32,
}

impl EgoContext {
    /// A context from its parts, with zero acceleration.
    pub const fn new(speed: f32, yaw_rate: f32, curvature: f32) -> Self {
        Self {
            speed,
            accel: 0.0,
            yaw_rate,
            curvature,
        }
    }

    /// The same context with a longitudinal acceleration.
    pub const fn with_accel(self, accel: f32) -> Self {
        Self { accel, ..self }
    }

    /// The context of a measured ego motion, with the same curvature rule as the ego field:
    /// κ = tan(δ)/L when a steering angle is given, otherwise κ = tan(atan(L·ω/v))/L = ω/v, and
    /// κ = 0 below [`MIN_SPEED_FOR_CURVATURE`]. The speed is negated when reversing.
    ///
    /// Rejects non-finite or out-of-range speed, yaw rate, steering angle or wheelbase.
    pub fn from_motion(ego: &EgoMotion, vehicle: &VehicleParams) -> Result<Self, PredictError> {
        if !(ego.speed.is_finite() && ego.speed >= 0.0 && ego.speed <= limits::MAX_EGO_SPEED) {
            return Err(PredictError::InvalidEgo(Quantity::EgoSpeed));
        }
        if !(ego.yaw_rate.is_finite() && libm::fabsf(ego.yaw_rate) <= limits::MAX_EGO_YAW_RATE) {
            return Err(PredictError::InvalidEgo(Quantity::EgoYawRate));
        }
        let speed = match ego.direction {
            Direction::Backward => -ego.speed,
            Direction::Forward | Direction::Standstill => ego.speed,
        };
        let curvature = match ego.steering_angle {
            Some(delta) => {
                if !(delta.is_finite() && libm::fabsf(delta) <= limits::MAX_STEERING_ANGLE) {
                    return Err(PredictError::InvalidEgo(Quantity::EgoCurvature));
                }
                let l = vehicle.wheelbase;
                if !(l.is_finite() && l > 0.1) {
                    return Err(PredictError::InvalidEgo(Quantity::Wheelbase));
                }
                libm::tanf(delta) / l
            }
            None if libm::fabsf(speed) >= MIN_SPEED_FOR_CURVATURE => ego.yaw_rate / speed,
            None => 0.0,
        };
        let curvature = curvature.clamp(-limits::MAX_EGO_CURVATURE, limits::MAX_EGO_CURVATURE);
        Ok(Self::new(speed, ego.yaw_rate, curvature))
    }

    /// Checks every field is finite and within [`limits`].
    pub fn validate(&self) -> Result<(), PredictError> {
        let ok = |v: f32, max: f32| v.is_finite() && libm::fabsf(v) <= max;
        if !ok(self.speed, limits::MAX_EGO_SPEED) {
            return Err(PredictError::InvalidEgo(Quantity::EgoSpeed));
        }
        if !ok(self.accel, limits::MAX_EGO_ACCEL) {
            return Err(PredictError::InvalidEgo(Quantity::EgoAccel));
        }
        if !ok(self.yaw_rate, limits::MAX_EGO_YAW_RATE) {
            return Err(PredictError::InvalidEgo(Quantity::EgoYawRate));
        }
        if !ok(self.curvature, limits::MAX_EGO_CURVATURE) {
            return Err(PredictError::InvalidEgo(Quantity::EgoCurvature));
        }
        Ok(())
    }

    /// The ego's ground velocity in its own frame.
    pub fn ground_velocity(&self) -> Vec2 {
        Vec2::new(self.speed, 0.0)
    }

    /// The ego's ground acceleration in its own frame: longitudinal `accel` and the centripetal
    /// v·ω. The ARS408 relative acceleration is a plain difference of ground accelerations
    /// (no rotating-frame terms, see docs/ars408.md), so this is what must be added back.
    pub fn ground_accel(&self) -> Vec2 {
        Vec2::new(self.accel, self.speed * self.yaw_rate)
    }
}
