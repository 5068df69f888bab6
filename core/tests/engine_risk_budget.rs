//! The per-cycle F budget: F is computed for exactly `max_risk_objects` objects of a full
//! snapshot, and the object the warning is about is always among them.

mod support;

use edrf_core::{
    EgoMotion, Engine, Level, Object, Params, Snapshot, Timestamp, Vec2, VehicleParams, WarnConfig,
    MAX_OBJECTS,
};

/// A moving car (the shared test object) with its own radar ID.
fn object(id: u8, x: f32, y: f32, vx: f32) -> Object {
    Object {
        id,
        ..support::object(Vec2::new(x, y), Vec2::new(vx, 0.0))
    }
}

/// 63 neighbours spread over the grid, mostly out of the corridor, and one stopped car in
/// the lane at 40 m (ID 42) that the ego closes on at 20 m/s.
fn scene(t: Timestamp, cycle: u16, x_threat: f32) -> Snapshot {
    let mut s = Snapshot::empty(cycle, t);
    for i in 0..MAX_OBJECTS {
        let o = if i == 42 {
            object(42, x_threat, 0.0, -20.0)
        } else {
            let x = 5.0 + 1.7 * i as f32;
            let y = if i % 2 == 0 { 4.0 } else { -4.0 } + (i % 3) as f32 * 3.5;
            object(i as u8, x, y, (i % 5) as f32 - 2.0)
        };
        s.objects.push(o).unwrap();
    }
    s
}

#[test]
fn f_is_computed_for_the_budgeted_most_threatening_objects() {
    let cfg = WarnConfig::DEFAULT;
    assert!(usize::from(cfg.max_risk_objects) < MAX_OBJECTS);
    let mut e = Engine::with_config(VehicleParams::PASSENGER_CAR, Params::PAPER, cfg);
    let mut warned = false;
    for cycle in 0..12u16 {
        let t = Timestamp::from_millis(1000 + 70 * u64::from(cycle));
        let x = 60.0 - 20.0 * 0.07 * f32::from(cycle);
        let out = e.step(&EgoMotion::new(20.0, 0.0, t), Some(&scene(t, cycle, x)), t);
        let evaluated = out.objects.iter().filter(|r| r.f_evaluated).count();
        assert_eq!(
            evaluated,
            usize::from(cfg.max_risk_objects),
            "cycle {cycle}"
        );
        for r in out.objects.iter().filter(|r| !r.f_evaluated) {
            assert_eq!(r.why.f, 0.0, "object {} has F without evaluation", r.id);
        }
        let threat = out.objects.iter().find(|r| r.id == 42).unwrap();
        assert!(
            threat.f_evaluated,
            "cycle {cycle}: the in-lane threat has no F"
        );
        assert!(threat.why.f > 0.0, "cycle {cycle}: F {}", threat.why.f);
        if out.fcw.level == Level::Warning {
            assert_eq!(out.fcw.object, Some(42));
            assert_eq!(out.fcw.why.f, threat.why.f);
            warned = true;
        }
    }
    assert!(
        warned,
        "the closing in-lane car never raised the FCW warning"
    );
}

#[test]
fn a_larger_budget_evaluates_every_usable_object() {
    let cfg = WarnConfig {
        max_risk_objects: MAX_OBJECTS as u8,
        ..WarnConfig::DEFAULT
    };
    let mut e = Engine::with_config(VehicleParams::PASSENGER_CAR, Params::PAPER, cfg);
    let t = Timestamp::from_millis(1000);
    let out = e.step(&EgoMotion::new(20.0, 0.0, t), Some(&scene(t, 0, 60.0)), t);
    assert_eq!(
        out.objects.iter().filter(|r| r.f_evaluated).count(),
        MAX_OBJECTS
    );
}
