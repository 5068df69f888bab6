//! Shared builders for the predictor tests.
#![allow(dead_code)]

use edrf_core::predict::{EgoContext, KinematicPredictor, ModeKind, ModeKinds};
use edrf_core::{DynProp, Modes, Object, ObjectClass, Vec2};

/// A moving car at `position` with relative velocity `v_rel`, no acceleration, no heading.
pub fn car(position: Vec2, v_rel: Vec2) -> Object {
    Object {
        id: 7,
        position,
        velocity_rel: v_rel,
        accel_rel: Vec2::ZERO,
        heading: None,
        length: 4.6,
        width: 1.8,
        class: ObjectClass::Car,
        dyn_prop: DynProp::Moving,
        prob_exist: Some(0.99),
        rcs: 5.0,
    }
}

/// A straight-road ego at `speed`.
pub fn straight(speed: f32) -> EgoContext {
    EgoContext::new(speed, 0.0, 0.0)
}

/// Runs the default predictor.
pub fn predict(object: &Object, ego: &EgoContext) -> (Modes, ModeKinds) {
    let mut modes = Modes::new();
    let mut kinds = ModeKinds::new();
    KinematicPredictor::default()
        .predict_with_kinds(object, ego, &mut modes, &mut kinds)
        .expect("valid input");
    (modes, kinds)
}

/// Index of the mode of `kind`.
pub fn find(kinds: &ModeKinds, kind: ModeKind) -> Option<usize> {
    kinds.iter().position(|k| *k == kind)
}

/// Probability of the mode of `kind`, 0 when absent.
pub fn prob(modes: &Modes, kinds: &ModeKinds, kind: ModeKind) -> f32 {
    find(kinds, kind).map_or(0.0, |i| modes[i].probability)
}

/// The most probable mode's kind.
pub fn dominant(modes: &Modes, kinds: &ModeKinds) -> ModeKind {
    let mut best = 0;
    for (i, m) in modes.iter().enumerate() {
        if m.probability > modes[best].probability {
            best = i;
        }
    }
    kinds[best]
}

/// Polyline length.
pub fn length(path: &[Vec2]) -> f32 {
    path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// Distance from `p` to segment `a`–`b`.
pub fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let l2 = ab.norm2();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

/// Distance from `p` to the polyline.
pub fn dist_to_path(p: Vec2, path: &[Vec2]) -> f32 {
    if path.len() == 1 {
        return (p - path[0]).norm();
    }
    path.windows(2)
        .map(|w| dist_to_segment(p, w[0], w[1]))
        .fold(f32::INFINITY, f32::min)
}
