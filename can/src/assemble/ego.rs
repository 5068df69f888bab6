//! The ego-motion inputs, with the time each was last received.

use edrf_core::{Direction, EgoMotion, Timestamp};

/// When each ego input was last received; `None` when never. [`EgoMotion`] stamps a never
/// received input with time 0, which a log starting at 0 could mistake for fresh; this tells
/// the two apart.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoInputs {
    /// 0x300 SpeedInformation.
    pub speed: Option<Timestamp>,
    /// 0x301 YawRateInformation.
    pub yaw_rate: Option<Timestamp>,
    /// 0x3E0 EDRF_Steering (valid and E2E-clean).
    pub steering: Option<Timestamp>,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct EgoTracker {
    pub(crate) speed: f32,
    pub(crate) direction: Direction,
    pub(crate) yaw_rate: f32,
    pub(crate) steering: f32,
    pub(crate) inputs: EgoInputs,
}

impl EgoTracker {
    pub(crate) const fn new() -> Self {
        Self {
            speed: 0.0,
            direction: Direction::Standstill,
            yaw_rate: 0.0,
            steering: 0.0,
            inputs: EgoInputs {
                speed: None,
                yaw_rate: None,
                steering: None,
            },
        }
    }

    /// The motion as of `now`: the steering angle only while younger than `steering_timeout`.
    pub(crate) fn motion(&self, now: Timestamp, steering_timeout_us: u64) -> EgoMotion {
        let steering_angle = self
            .inputs
            .steering
            .filter(|t| now.as_micros().saturating_sub(t.as_micros()) <= steering_timeout_us)
            .map(|_| self.steering);
        EgoMotion {
            speed: self.speed,
            direction: self.direction,
            yaw_rate: self.yaw_rate,
            steering_angle,
            speed_time: self.inputs.speed.unwrap_or_default(),
            yaw_rate_time: self.inputs.yaw_rate.unwrap_or_default(),
        }
    }
}
