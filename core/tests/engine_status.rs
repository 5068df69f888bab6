//! Input gating: degraded, timeout and recovery sequences, reversing, the speed range edges
//! and the existence filter.

use edrf_core::warn::CycleFault;
use edrf_core::{
    Direction, DynProp, EgoMotion, Engine, Level, Object, ObjectClass, Params, Snapshot, Status,
    Timestamp, Vec2, VehicleParams, WarnConfig,
};

const KMH: f32 = 1.0 / 3.6;

fn engine() -> Engine {
    Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER)
}

/// A stationary car straight ahead at `range` m from the bumper (position is its near face).
fn stationary_ahead(id: u8, range: f32, ego_speed: f32) -> Object {
    Object {
        id,
        position: Vec2::new(
            range + VehicleParams::PASSENGER_CAR.front_overhang_from_rear_axle,
            0.0,
        ),
        velocity_rel: Vec2::new(-ego_speed, 0.0),
        accel_rel: Vec2::ZERO,
        heading: None,
        length: 4.6,
        width: 1.8,
        class: ObjectClass::Car,
        dyn_prop: DynProp::Stationary,
        prob_exist: Some(1.0),
        rcs: 10.0,
    }
}

fn snap(counter: u16, t: Timestamp, objects: &[Object]) -> Snapshot {
    let mut s = Snapshot::empty(counter, t);
    for o in objects {
        s.objects.push(*o).unwrap();
    }
    s
}

fn ms(x: u64) -> Timestamp {
    Timestamp::from_millis(x)
}

/// Drives 20 m/s at a stationary car 25 m ahead (required deceleration far above the
/// warning threshold) for `cycles` cycles of 70 ms from `start`, returning the last status
/// and FCW level.
fn closing_cycles(e: &mut Engine, start: u64, cycles: u64) -> (Status, Level) {
    let mut last = (Status::NotAvailable, Level::Off);
    for i in 0..cycles {
        let t = ms(start + 70 * i);
        let ego = EgoMotion::new(20.0, 0.0, t);
        let out = e.step(
            &ego,
            Some(&snap(i as u16, t, &[stationary_ahead(3, 25.0, 20.0)])),
            t,
        );
        last = (out.status, out.fcw.level);
    }
    last
}

#[test]
fn urgent_case_warns_after_debounce_and_names_object() {
    let mut e = engine();
    let t0 = ms(1000);
    let ego = EgoMotion::new(20.0, 0.0, t0);
    let out = e.step(
        &ego,
        Some(&snap(0, t0, &[stationary_ahead(3, 25.0, 20.0)])),
        t0,
    );
    assert_eq!(out.status, Status::Ok);
    assert_eq!(
        out.fcw.level,
        Level::Off,
        "one cycle is not enough (debounce)"
    );
    let t1 = ms(1070);
    let ego = EgoMotion::new(20.0, 0.0, t1);
    let out = e.step(
        &ego,
        Some(&snap(1, t1, &[stationary_ahead(3, 25.0, 20.0)])),
        t1,
    );
    assert_eq!(out.fcw.level, Level::Warning);
    assert_eq!(out.fcw.object, Some(3));
    assert!(out.fcw.why.required_decel > 3.5);
    assert!((out.fcw.why.range - 25.0).abs() < 0.01);
    assert!((out.fcw.why.ttc.unwrap() - 1.25).abs() < 0.01);
    assert!(out.fcw.why.f >= 0.0);
}

#[test]
fn dropped_cycle_degrades_at_once_and_recovers_after_debounce() {
    let mut e = engine();
    assert_eq!(
        closing_cycles(&mut e, 1000, 3),
        (Status::Ok, Level::Warning)
    );
    let t = ms(1210);
    let out = e.step(&EgoMotion::new(20.0, 0.0, t), None, t);
    assert_eq!(out.status, Status::Degraded);
    assert_eq!(out.fcw.level, Level::Off);
    assert_eq!(out.cut_in.level, Level::Off);
    assert_eq!(e.diagnostics().dropped, 1);
    assert_eq!(
        e.diagnostics().last_fault.map(|f| f.0),
        Some(CycleFault::Dropped)
    );
    // First complete cycle after the drop: Ok, but the debounce restarts.
    assert_eq!(closing_cycles(&mut e, 1280, 1), (Status::Ok, Level::Off));
    assert_eq!(
        closing_cycles(&mut e, 1350, 1),
        (Status::Ok, Level::Warning)
    );
}

#[test]
fn stale_ego_speed_or_yaw_is_input_timeout() {
    let cfg = WarnConfig::DEFAULT;
    for stale_speed in [true, false] {
        let mut e = engine();
        closing_cycles(&mut e, 1000, 3);
        let now = ms(1210);
        let old = Timestamp::from_micros(now.as_micros() - (cfg.input_timeout * 1e6) as u64 - 1000);
        let mut ego = EgoMotion::new(20.0, 0.0, now);
        if stale_speed {
            ego.speed_time = old;
        } else {
            ego.yaw_rate_time = old;
        }
        let out = e.step(
            &ego,
            Some(&snap(9, now, &[stationary_ahead(3, 25.0, 20.0)])),
            now,
        );
        assert_eq!(out.status, Status::InputTimeout);
        assert_eq!(out.fcw.level, Level::Off);
        assert_eq!(e.diagnostics().ego_stale, 1);
    }
}

#[test]
fn ego_just_inside_timeout_is_fresh() {
    let mut e = engine();
    let now = ms(2000);
    let mut ego = EgoMotion::new(20.0, 0.0, now);
    ego.speed_time = ms(1810);
    let out = e.step(&ego, Some(&snap(0, now, &[])), now);
    assert_eq!(out.status, Status::Ok);
}

#[test]
fn stale_snapshot_is_input_timeout_and_recovers() {
    let mut e = engine();
    closing_cycles(&mut e, 1000, 3);
    let now = ms(1500);
    let ego = EgoMotion::new(20.0, 0.0, now);
    let out = e.step(
        &ego,
        Some(&snap(7, ms(1250), &[stationary_ahead(3, 25.0, 20.0)])),
        now,
    );
    assert_eq!(out.status, Status::InputTimeout);
    assert_eq!(out.fcw.level, Level::Off);
    assert_eq!(e.diagnostics().snapshot_stale, 1);
    assert_eq!(
        closing_cycles(&mut e, 1570, 2),
        (Status::Ok, Level::Warning)
    );
}

#[test]
fn repeated_snapshot_does_not_complete_a_debounce() {
    let mut e = engine();
    let s = snap(0, ms(1000), &[stationary_ahead(3, 25.0, 20.0)]);
    let out = e.step(&EgoMotion::new(20.0, 0.0, ms(1000)), Some(&s), ms(1000));
    assert_eq!(out.fcw.level, Level::Off);
    let out = e.step(&EgoMotion::new(20.0, 0.0, ms(1070)), Some(&s), ms(1070));
    assert_eq!(
        out.fcw.level,
        Level::Off,
        "the same cycle twice is one measurement"
    );
    assert_eq!(e.diagnostics().repeated, 1);
}

#[test]
fn no_warnings_while_reversing() {
    let mut e = engine();
    for i in 0..10u64 {
        let t = ms(1000 + 70 * i);
        let mut ego = EgoMotion::new(20.0, 0.0, t);
        ego.direction = Direction::Backward;
        let out = e.step(
            &ego,
            Some(&snap(i as u16, t, &[stationary_ahead(3, 25.0, 20.0)])),
            t,
        );
        assert_eq!(out.status, Status::NotAvailable);
        assert_eq!(out.fcw.level, Level::Off);
        assert_eq!(
            out.objects.len(),
            1,
            "objects are still assessed for display"
        );
    }
}

#[test]
fn speed_range_edges() {
    for (kmh, live) in [(9.9, false), (10.1, true), (144.9, true), (145.1, false)] {
        let v = kmh * KMH;
        let mut e = engine();
        let mut last = Level::Off;
        for i in 0..4u64 {
            let t = ms(1000 + 70 * i);
            // 0.6 s of reaction distance left: urgent at any speed.
            let range = v * 0.6 + 0.5;
            let out = e.step(
                &EgoMotion::new(v, 0.0, t),
                Some(&snap(i as u16, t, &[stationary_ahead(1, range, v)])),
                t,
            );
            assert_eq!(
                out.status == Status::Ok,
                live,
                "{kmh} km/h status {:?}",
                out.status
            );
            last = out.fcw.level;
        }
        assert_eq!(last == Level::Warning, live, "{kmh} km/h");
    }
}

#[test]
fn existence_filter() {
    for (p, counts) in [
        (Some(0.5), false),
        (Some(0.74), false),
        (Some(0.75), true),
        (None, true),
        (Some(f32::NAN), false),
    ] {
        let mut e = engine();
        let mut last = Level::Off;
        for i in 0..3u64 {
            let t = ms(1000 + 70 * i);
            let mut o = stationary_ahead(4, 25.0, 20.0);
            o.prob_exist = p;
            let out = e.step(
                &EgoMotion::new(20.0, 0.0, t),
                Some(&snap(i as u16, t, &[o])),
                t,
            );
            last = out.fcw.level;
        }
        assert_eq!(last == Level::Warning, counts, "prob {p:?}");
        assert_eq!(e.diagnostics().low_existence > 0, !counts, "prob {p:?}");
    }
}

#[test]
fn invalid_ego_is_degraded() {
    for (speed, yaw) in [(f32::NAN, 0.0), (20.0, f32::INFINITY), (-1.0, 0.0)] {
        let mut e = engine();
        let t = ms(1000);
        let out = e.step(&EgoMotion::new(speed, yaw, t), Some(&snap(0, t, &[])), t);
        assert_eq!(out.status, Status::Degraded, "{speed} {yaw}");
        assert_eq!(e.diagnostics().ego_invalid, 1);
    }
}

#[test]
fn before_any_cycle_status_is_not_available() {
    let e = engine();
    assert_eq!(e.outputs().status, Status::NotAvailable);
    assert_eq!(e.outputs().fcw.level, Level::Off);
}

#[test]
fn reset_engine_behaves_as_a_new_one() {
    // A run that warns, degrades once and leaves diagnostics behind.
    let mut e = engine();
    closing_cycles(&mut e, 0, 6);
    e.step(&EgoMotion::new(20.0, 0.0, ms(500)), None, ms(500));
    assert_ne!(e.outputs().cycle, 0);
    assert_ne!(e.diagnostics().dropped, 0);
    e.reset();
    assert_eq!(e.outputs(), engine().outputs());
    assert_eq!(e.diagnostics(), engine().diagnostics());
    assert!(e.objects().is_empty());
    // Stepped again from the same start, it gives exactly the outputs a new engine gives.
    let mut fresh = engine();
    for i in 0..6u64 {
        let t = ms(10_000 + 70 * i);
        let ego = EgoMotion::new(20.0, 0.0, t);
        let s = snap(i as u16, t, &[stationary_ahead(3, 25.0, 20.0)]);
        let a = e.step(&ego, Some(&s), t).clone();
        let b = fresh.step(&ego, Some(&s), t).clone();
        assert_eq!(a, b, "cycle {i}");
    }
    assert_eq!(e.outputs().fcw.level, Level::Warning);
}
