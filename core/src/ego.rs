//! The ego vehicle: its measured motion and its fixed parameters.

use crate::object::ObjectClass;
use crate::time::Timestamp;

/// Direction of travel reported with the speed (ARS408 `RadarDevice_SpeedDirection`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Direction {
    /// Standing still.
    Standstill,
    /// Driving forward.
    Forward,
    /// Reversing. No warnings are raised while reversing.
    Backward,
}

/// The ego motion as measured, with the time each input was last received, so the engine can
/// refuse stale inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoMotion {
    /// Speed over ground, m/s, never negative (the sign is in `direction`).
    pub speed: f32,
    /// Direction of travel.
    pub direction: Direction,
    /// Yaw rate, rad/s, positive turning left.
    pub yaw_rate: f32,
    /// Road-wheel steering angle δ, rad, positive left, when the vehicle provides one. When
    /// `None`, δ is derived from yaw rate and speed: δ = atan(L·ω / v).
    pub steering_angle: Option<f32>,
    /// When the speed was last received.
    pub speed_time: Timestamp,
    /// When the yaw rate was last received.
    pub yaw_rate_time: Timestamp,
}

impl EgoMotion {
    /// Ego motion with all inputs stamped at `t`; convenient for tests and the planner.
    pub fn new(speed: f32, yaw_rate: f32, t: Timestamp) -> Self {
        Self {
            speed,
            direction: if speed > 0.0 {
                Direction::Forward
            } else {
                Direction::Standstill
            },
            yaw_rate,
            steering_angle: None,
            speed_time: t,
            yaw_rate_time: t,
        }
    }
}

/// Fixed parameters of the ego vehicle, from the vehicle configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VehicleParams {
    /// Wheelbase L, m.
    pub wheelbase: f32,
    /// Mass m, kg.
    pub mass: f32,
    /// Class, for the type factor T of the virtual mass.
    pub class: ObjectClass,
    /// Overall length, m.
    pub length: f32,
    /// Overall width, m.
    pub width: f32,
    /// Distance from the rear axle (the ego reference point) to the front bumper, m. Ranges
    /// and TTC are measured from the bumper.
    pub front_overhang_from_rear_axle: f32,
}

impl VehicleParams {
    /// A mid-size passenger car (2.7 m wheelbase, 1600 kg, 4.7 × 1.85 m).
    pub const PASSENGER_CAR: VehicleParams = VehicleParams {
        wheelbase: 2.7,
        mass: 1600.0,
        class: ObjectClass::Car,
        length: 4.7,
        width: 1.85,
        front_overhang_from_rear_axle: 3.7,
    };
}
