//! The engine beside the constant-velocity TTC baseline on simple cases: both warn on a
//! closing stationary target, the engine earlier (it accounts for the reaction time), and
//! only the baseline fires on an adjacent-lane car ahead on a curve.

mod engine_sim;

use edrf_core::baseline::Baseline;
use edrf_core::{Level, VehicleParams};
use engine_sim::{engine, Car, World};

/// Runs both on the same world; returns (engine first warning TTC, baseline first warning
/// TTC), constant-velocity TTC to car 0.
fn both(mut w: World, seconds: f64) -> (Option<f64>, Option<f64>) {
    let mut e = engine();
    let mut b = Baseline::new(VehicleParams::PASSENGER_CAR);
    let (mut te, mut tb) = (None, None);
    while w.t < seconds {
        let snap = w.snapshot();
        let ego = w.ego_motion();
        let ttc = w.ttc0().map(|t| t.0);
        if e.step(&ego, Some(&snap), w.now()).fcw.level == Level::Warning && te.is_none() {
            te = ttc;
        }
        if b.step(&ego, Some(&snap), w.now()).fcw.level == Level::Warning && tb.is_none() {
            tb = ttc;
        }
        w.advance(0.07);
    }
    (te, tb)
}

#[test]
fn both_warn_on_a_stationary_target_engine_earlier() {
    let v = 80.0 / 3.6;
    let (te, tb) = both(
        World::new(0.0, v, vec![Car::ahead(1, 130.0, 0.0, 0.0)]),
        6.5,
    );
    let (te, tb) = (te.expect("engine warned"), tb.expect("baseline warned"));
    assert!((2.4..=2.7).contains(&tb), "baseline at TTC {tb}");
    assert!(te > tb + 1.0, "engine at TTC {te}, baseline {tb}");
}

#[test]
fn only_the_baseline_warns_on_adjacent_lane_traffic_in_a_curve() {
    let v = 90.0 / 3.6;
    // A much slower car in the right lane of a left-hand 250 m curve: when its TTC is 2.6 s
    // (43 m) the road has turned 3.7 m to the left, so on a straight corridor it sits right in
    // front.
    let world = World::new(
        1.0 / 250.0,
        v,
        vec![Car::ahead(1, 80.0, -3.5, v - 60.0 / 3.6)],
    );
    let (te, tb) = both(world, 5.0);
    assert_eq!(te, None, "engine warned");
    assert!(
        tb.is_some(),
        "baseline did not warn: the case does not test what it claims"
    );
}
