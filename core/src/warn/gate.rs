//! Input gating: whether this cycle's inputs may produce warnings at all, and if not, which
//! status says why.

use crate::ego::{Direction, EgoMotion};
use crate::object::Snapshot;
use crate::output::Status;
use crate::time::Timestamp;

use super::config::WarnConfig;
use super::diag::CycleFault;

/// The verdict on one cycle's inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Gate {
    /// Fresh and inside the operating range: warnings are live.
    Live,
    /// Fresh, but outside the operating range (speed, reversing): objects are assessed for
    /// display, warnings are off.
    OutOfRange,
    /// Unusable: the status to report and the fault to count.
    Refused(Status, CycleFault),
}

impl Gate {
    /// The status this verdict reports.
    pub fn status(&self) -> Status {
        match self {
            Gate::Live => Status::Ok,
            Gate::OutOfRange => Status::NotAvailable,
            Gate::Refused(s, _) => *s,
        }
    }
}

/// Age of `t` at `now`, s. A time stamp from the future (clock skew between the CAN task and
/// the caller) counts as age 0 rather than as stale: the data did arrive.
fn age(now: Timestamp, t: Timestamp) -> f32 {
    now.seconds_since(t)
}

/// Judges the inputs, in order of severity: invalid or stale ego motion first (it affects
/// every object), then a dropped or stale snapshot, then the operating range.
pub fn judge(
    ego: &EgoMotion,
    snapshot: Option<&Snapshot>,
    now: Timestamp,
    cfg: &WarnConfig,
) -> Gate {
    if !(ego.speed.is_finite() && ego.speed >= 0.0 && ego.yaw_rate.is_finite()) {
        return Gate::Refused(Status::Degraded, CycleFault::EgoInvalid);
    }
    // `<=` is false for a NaN timeout, so a broken configuration refuses every input.
    let fresh = |t: Timestamp| age(now, t) <= cfg.input_timeout;
    if !(fresh(ego.speed_time) && fresh(ego.yaw_rate_time)) {
        return Gate::Refused(Status::InputTimeout, CycleFault::EgoStale);
    }
    let Some(snapshot) = snapshot else {
        return Gate::Refused(Status::Degraded, CycleFault::Dropped);
    };
    if !fresh(snapshot.time) {
        return Gate::Refused(Status::InputTimeout, CycleFault::SnapshotStale);
    }
    let in_range = ego.speed >= cfg.min_speed && ego.speed <= cfg.max_speed;
    if ego.direction == Direction::Backward || !in_range {
        return Gate::OutOfRange;
    }
    Gate::Live
}
