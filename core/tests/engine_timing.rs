//! Debounce and hysteresis timings at the ends of the ARS408 cycle range (60 and 75 ms):
//! raise on the 2nd consecutive cycle, hold at least 1.0 s and 3 cycles after the condition
//! vanishes, and no flicker on a condition that toggles every cycle.

use edrf_core::{
    DynProp, EgoMotion, Engine, Level, Object, ObjectClass, Params, Snapshot, Timestamp, Vec2,
    VehicleParams, WarnConfig,
};

fn urgent(id: u8) -> Object {
    Object {
        id,
        position: Vec2::new(3.7 + 25.0, 0.2),
        velocity_rel: Vec2::new(-20.0, 0.0),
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

fn step(e: &mut Engine, k: u64, t_us: u64, with: bool) -> Level {
    let t = Timestamp::from_micros(t_us);
    let mut s = Snapshot::empty(k as u16, t);
    if with {
        s.objects.push(urgent(5)).unwrap();
    }
    e.step(&EgoMotion::new(20.0, 0.0, t), Some(&s), t).fcw.level
}

#[test]
fn raise_on_second_cycle_and_hold_one_second_at_both_cycle_ends() {
    let cfg = WarnConfig::DEFAULT;
    for cycle_us in [60_000u64, 75_000] {
        let mut e = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
        let mut t = 1_000_000;
        assert_eq!(step(&mut e, 0, t, true), Level::Off);
        t += cycle_us;
        assert_eq!(step(&mut e, 1, t, true), Level::Warning);
        let raised = t;
        // The object disappears: the warning holds.
        let mut k = 2;
        let dropped_at = loop {
            t += cycle_us;
            let level = step(&mut e, k, t, false);
            k += 1;
            if level == Level::Off {
                break t;
            }
            assert!(k < 100, "never released");
        };
        let held = (dropped_at - raised) as f32 * 1e-6;
        assert!(held >= cfg.min_hold_time, "{cycle_us}: held {held} s");
        assert!(
            held < cfg.min_hold_time + 2.0 * cycle_us as f32 * 1e-6,
            "{cycle_us}: held {held} s, longer than the hold time plus one cycle"
        );
        // Releasing needs `release_cycles` cycles without the condition: at 75 ms, 3 cycles are
        // well inside the 1 s hold, so the hold time is what binds.
        assert!(k - 2 >= u64::from(cfg.release_cycles));
    }
}

#[test]
fn toggling_every_cycle_never_raises() {
    let mut e = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
    let mut t = 1_000_000;
    for k in 0..40 {
        assert_eq!(step(&mut e, k, t, k % 2 == 0), Level::Off, "cycle {k}");
        t += 70_000;
    }
}

#[test]
fn raising_is_measured_in_cycles_not_time() {
    // Two cycles 1 ms apart raise just as two cycles 75 ms apart do: each is a measurement.
    let mut e = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
    assert_eq!(step(&mut e, 0, 1_000_000, true), Level::Off);
    assert_eq!(step(&mut e, 1, 1_001_000, true), Level::Warning);
}
