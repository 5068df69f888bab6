//! Monotonic time, in microseconds.

/// A point on a monotonic clock, in microseconds. The origin is arbitrary (boot, or the first
/// frame of a log); only differences are used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Timestamp(pub u64);

impl Timestamp {
    /// A timestamp from microseconds.
    pub const fn from_micros(us: u64) -> Self {
        Self(us)
    }
    /// A timestamp from milliseconds.
    pub const fn from_millis(ms: u64) -> Self {
        Self(ms * 1000)
    }
    /// Microseconds since the origin.
    pub const fn as_micros(self) -> u64 {
        self.0
    }
    /// Seconds since the origin, as `f32` (loses precision after about 2 hours; use
    /// [`Timestamp::seconds_since`] for differences).
    pub fn as_secs_f32(self) -> f32 {
        self.0 as f32 * 1e-6
    }
    /// `self - earlier` in seconds, zero when `earlier` is later than `self`.
    pub fn seconds_since(self, earlier: Timestamp) -> f32 {
        self.0.saturating_sub(earlier.0) as f32 * 1e-6
    }
}
