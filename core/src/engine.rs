//! The one entry point an ECU calls per radar cycle.
//!
//! Owned by the warning work (issue 4); this first shape fixes the signature so the CAN layer,
//! the host and the firmware can be written against it.

use crate::ego::{EgoMotion, VehicleParams};
use crate::object::Snapshot;
use crate::output::Outputs;
use crate::params::Params;
use crate::time::Timestamp;

/// The warning engine: all state lives inside, in fixed memory.
pub struct Engine {
    params: Params,
    vehicle: VehicleParams,
    outputs: Outputs,
}

impl Engine {
    /// An engine for a vehicle, with the given field parameters.
    pub fn new(vehicle: VehicleParams, params: Params) -> Self {
        Self {
            params,
            vehicle,
            outputs: Outputs::default(),
        }
    }

    /// One radar cycle. `snapshot` is `None` when the cycle was dropped as incomplete (the
    /// engine then reports [`crate::Status::Degraded`]). `now` is the monotonic time of the
    /// call.
    pub fn step(&mut self, ego: &EgoMotion, snapshot: Option<&Snapshot>, now: Timestamp) -> &Outputs {
        let _ = (ego, snapshot, now, &self.params, &self.vehicle);
        self.outputs.cycle = self.outputs.cycle.wrapping_add(1);
        &self.outputs
    }
}
