//! The ECU path exactly as the firmware runs it: frames into edrf-can's [`Assembler`], each
//! complete or dropped cycle into a warner.

use edrf_can::{Assembler, AssemblerConfig, Event, Mounting};
use edrf_core::baseline::Baseline;
use edrf_core::{
    EgoMotion, Engine, ObjectClass, Outputs, Params, Snapshot, Timestamp, VehicleParams,
};
use edrf_host::scenario::VehicleSpec;

/// Something that turns cycles into warnings: the EDRF engine or the TTC baseline.
pub trait Warner {
    /// Short name for reports.
    fn name(&self) -> &'static str;
    /// One radar cycle.
    fn step(&mut self, ego: &EgoMotion, snapshot: Option<&Snapshot>, now: Timestamp) -> &Outputs;
}

impl Warner for Engine {
    fn name(&self) -> &'static str {
        "EDRF"
    }
    fn step(&mut self, ego: &EgoMotion, snapshot: Option<&Snapshot>, now: Timestamp) -> &Outputs {
        Engine::step(self, ego, snapshot, now)
    }
}

impl Warner for Baseline {
    fn name(&self) -> &'static str {
        "TTC baseline"
    }
    fn step(&mut self, ego: &EgoMotion, snapshot: Option<&Snapshot>, now: Timestamp) -> &Outputs {
        Baseline::step(self, ego, snapshot, now)
    }
}

/// Which warner a run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The EDRF engine with its default configuration.
    Edrf,
    /// The constant-velocity TTC baseline.
    Baseline,
}

/// The core's vehicle parameters for a scenario's vehicle.
pub fn vehicle_params(v: &VehicleSpec) -> VehicleParams {
    VehicleParams {
        wheelbase: v.wheelbase as f32,
        mass: v.mass as f32,
        class: ObjectClass::Car,
        length: v.length as f32,
        width: v.width as f32,
        front_overhang_from_rear_axle: v.front_overhang as f32,
    }
}

/// A fresh warner of `kind` for the vehicle.
pub fn warner(kind: Kind, v: &VehicleSpec) -> Box<dyn Warner> {
    let p = vehicle_params(v);
    match kind {
        Kind::Edrf => Box::new(Engine::new(p, Params::PAPER)),
        Kind::Baseline => Box::new(Baseline::new(p)),
    }
}

/// The assembler configured for the vehicle's radar.
pub fn assembler(v: &VehicleSpec) -> Assembler {
    Assembler::new(AssemblerConfig {
        sensor_id: v.sensor_id,
        mounting: Mounting {
            x: v.radar_x as f32,
            y: v.radar_y as f32,
            yaw: (v.radar_yaw_deg as f32).to_radians(),
        },
        ..AssemblerConfig::default()
    })
}

/// What one engine step saw and said.
#[derive(Clone, Debug)]
pub struct Cycle {
    /// When the step ran (the frame that completed or dropped the cycle), µs, scenario time.
    pub now: Timestamp,
    /// The cycle was dropped by the assembler.
    pub dropped: bool,
    /// The outputs.
    pub outputs: Outputs,
}

/// Assembler plus warner.
pub struct Ecu {
    asm: Assembler,
    warner: Box<dyn Warner>,
}

impl Ecu {
    /// An ECU for the vehicle running `kind`.
    pub fn new(kind: Kind, v: &VehicleSpec) -> Self {
        Self {
            asm: assembler(v),
            warner: warner(kind, v),
        }
    }

    /// The assembler (for its diagnostics).
    pub fn assembler(&self) -> &Assembler {
        &self.asm
    }

    /// Feeds one frame; returns the engine steps it caused (a frame can complete one cycle
    /// and reveal that others were lost, so there may be more than one).
    pub fn push<F: embedded_can::Frame>(&mut self, frame: &F, now: Timestamp) -> Vec<Cycle> {
        let mut steps = Vec::new();
        let mut event = self.asm.push(frame, now).map(own);
        while let Some(e) = event {
            if let Some(snapshot) = e {
                let ego = self.asm.ego();
                let dropped = snapshot.is_none();
                let outputs = self.warner.step(&ego, snapshot.as_ref(), now).clone();
                steps.push(Cycle {
                    now,
                    dropped,
                    outputs,
                });
            }
            // Drain the assembler's queue: it holds at most a few events per frame.
            event = self.asm.poll(now).map(own);
        }
        steps
    }
}

/// An event as owned data: `Some(Some(snapshot))` a complete cycle, `Some(None)` a dropped
/// one, `None` a stray report (no engine step).
fn own(e: Event<'_>) -> Option<Option<Snapshot>> {
    match e {
        Event::Cycle(s) => Some(Some(s.clone())),
        Event::Dropped(_) => Some(None),
        Event::Stray(_) => None,
    }
}
