//! Deterministic highway scenes for the benches and the side-by-side ratio
//! (`examples/reference_io.rs frame`): the same inputs on every run, without a `rand`
//! dependency in the core.

use edrf_core::{DynProp, EgoMotion, Object, ObjectClass, Snapshot, Timestamp, Vec2, MAX_OBJECTS};

/// xorshift64*: enough randomness to spread objects, reproducible everywhere.
pub struct Rng(u64);

impl Rng {
    /// A generator from a non-zero seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 40) as f32 / (1u64 << 24) as f32
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

/// The ego of every scene: 25 m/s (90 km/h) on a gentle left curve (R = 1250 m).
pub fn ego(t: Timestamp) -> EgoMotion {
    EgoMotion::new(25.0, 0.02, t)
}

/// `n` objects (at most [`MAX_OBJECTS`]) spread over five 3.5 m lanes from 10 m behind to
/// 110 m ahead: mostly cars at mixed speeds, some trucks and motorcycles, every fifth object
/// drifting across its lane (so lane-change modes are predicted), every seventh stopped.
pub fn highway(n: usize, seed: u64, t: Timestamp) -> Snapshot {
    let mut rng = Rng::new(seed);
    let mut snap = Snapshot::empty(0, t);
    for i in 0..n.min(MAX_OBJECTS) {
        let lane = (i % 5) as f32 - 2.0;
        let x = rng.range(-10.0, 110.0);
        let y = lane * 3.5 + rng.range(-0.4, 0.4);
        let stopped = i % 7 == 3;
        let ground = if stopped { 0.0 } else { rng.range(12.0, 33.0) };
        let lateral = if i % 5 == 1 {
            -lane.signum() * rng.range(0.5, 1.5)
        } else {
            0.0
        };
        let (class, length, width) = match i % 9 {
            4 => (ObjectClass::Truck, 12.0, 2.5),
            7 => (ObjectClass::Motorcycle, 2.2, 0.8),
            _ => (ObjectClass::Car, 4.6, 1.85),
        };
        let obj = Object {
            id: i as u8,
            position: Vec2::new(x, y),
            velocity_rel: Vec2::new(ground - 25.0, lateral),
            accel_rel: Vec2::new(if i % 6 == 2 { -3.0 } else { 0.0 }, 0.0),
            heading: Some(if ground > 1.0 {
                libm::atan2f(lateral, ground)
            } else {
                0.0
            }),
            length,
            width,
            class,
            dyn_prop: if stopped {
                DynProp::Stationary
            } else {
                DynProp::Moving
            },
            prob_exist: Some(0.99),
            rcs: 10.0,
        };
        // Capacity is MAX_OBJECTS and n is clamped to it.
        let _ = snap.objects.push(obj);
    }
    snap
}
