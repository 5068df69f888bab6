//! The ego's longitudinal acceleration, which the vehicle does not send: a low-pass filtered
//! derivative of the speed input.

use crate::time::Timestamp;

/// Beyond this the derivative is not a vehicle acceleration but a speed-signal glitch, m/s².
const MAX_PLAUSIBLE: f32 = 12.0;

/// Estimates the ego acceleration from successive speed samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoAccel {
    last: Option<(Timestamp, f32)>,
    accel: f32,
}

impl EgoAccel {
    /// No history: acceleration 0.
    pub const fn new() -> Self {
        Self {
            last: None,
            accel: 0.0,
        }
    }

    /// The current estimate, m/s².
    pub fn accel(&self) -> f32 {
        self.accel
    }

    /// Forgets the history, for when the speed input went stale: differentiating across a gap
    /// would spread one jump over the gap.
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// Feeds the speed received at `time` (signed, negative reversing). Only a sample newer
    /// than the previous one moves the estimate, so a repeated sample is not read as zero
    /// acceleration.
    pub fn update(&mut self, speed: f32, time: Timestamp, time_constant: f32) -> f32 {
        if !speed.is_finite() {
            return self.accel;
        }
        match self.last {
            Some((t0, v0)) if time > t0 => {
                let dt = time.seconds_since(t0);
                let raw = ((speed - v0) / dt).clamp(-MAX_PLAUSIBLE, MAX_PLAUSIBLE);
                let alpha = dt / (dt + time_constant.max(0.0));
                self.accel += alpha * (raw - self.accel);
                self.last = Some((time, speed));
            }
            Some(_) => {}
            None => self.last = Some((time, speed)),
        }
        self.accel
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_to_constant_deceleration() {
        let mut e = EgoAccel::new();
        let mut v = 20.0;
        for i in 0..100u64 {
            e.update(v, Timestamp::from_millis(i * 70), 0.5);
            v -= 4.0 * 0.07;
        }
        assert!((e.accel() + 4.0).abs() < 0.05, "{}", e.accel());
    }

    #[test]
    fn repeated_sample_does_not_move_it() {
        let mut e = EgoAccel::new();
        e.update(10.0, Timestamp::from_millis(0), 0.5);
        e.update(11.0, Timestamp::from_millis(100), 0.5);
        let a = e.accel();
        e.update(11.0, Timestamp::from_millis(100), 0.5);
        assert_eq!(e.accel(), a);
        assert!(a > 0.0);
    }
}
