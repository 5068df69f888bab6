//! The engine against the protocol points (docs/protocols.md) in an exact world: NHTSA
//! LVS/LVM/LVD warning times, Euro NCAP CCRs/CCRm with the robot driver, UN R157-style
//! cut-ins, and the false-alarm cases. The acceptance suites in `tests/` run the same cases
//! through the CAN chain with noise; these catch a broken rule in seconds.

mod engine_sim;

use engine_sim::{engine, Car, World};

const KMH: f64 = 1.0 / 3.6;

#[test]
fn nhtsa_lvs_lvm_lvd_warning_times() {
    // LVS: lead stopped.
    let mut w = World::new(0.0, 72.4 * KMH, vec![Car::ahead(1, 150.0, 0.0, 0.0)]);
    w.run(&mut engine(), 8.0);
    let (cv, _) = w.fcw_ttc.expect("LVS warned");
    eprintln!("LVS warning at TTC {cv:.2} s");
    assert!(cv >= 2.1, "LVS warning at TTC {cv}");

    // LVM: lead at 32.2 km/h.
    let mut w = World::new(0.0, 72.4 * KMH, vec![Car::ahead(1, 100.0, 0.0, 32.2 * KMH)]);
    w.run(&mut engine(), 12.0);
    let (cv, _) = w.fcw_ttc.expect("LVM warned");
    eprintln!("LVM warning at TTC {cv:.2} s");
    assert!(cv >= 2.0, "LVM warning at TTC {cv}");

    // LVD: both at 72.4 km/h, 30 m, lead brakes at 0.3 g from t = 1 s.
    fn brake(t: f64, c: &mut Car) {
        if t >= 1.0 {
            c.a = -0.3 * 9.81;
        }
    }
    let mut lead = Car::ahead(1, 30.0, 0.0, 72.4 * KMH);
    lead.script = brake;
    let mut w = World::new(0.0, 72.4 * KMH, vec![lead]);
    w.run(&mut engine(), 8.0);
    let (_, acc) = w.fcw_ttc.expect("LVD warned");
    eprintln!("LVD warning at acceleration-aware TTC {acc:.2} s");
    assert!(acc >= 2.4, "LVD warning at acceleration-aware TTC {acc}");
}

#[test]
fn euro_ncap_ccrs_robot_driver_avoids_every_point() {
    for kmh in [55.0, 60.0, 65.0, 70.0, 75.0, 80.0] {
        for overlap in [-0.5, -0.75, 1.0, 0.75, 0.5] {
            // Offset of the target centre for the overlap fraction of the ego width.
            let side: f64 = if overlap < 0.0 { -1.0 } else { 1.0 };
            let d = side * (1.0 - f64::abs(overlap)) * 1.85;
            let v = kmh * KMH;
            let mut w = World::new(0.0, v, vec![Car::ahead(1, v * 4.5, d, 0.0)]);
            w.robot = true;
            let impact = w.run(&mut engine(), 12.0);
            let ttc = w.fcw_ttc.map(|t| t.0);
            eprintln!("CCRs {kmh} km/h overlap {overlap}: warning TTC {ttc:?}, impact {impact:?}");
            assert!(
                impact.is_none_or(|s| s < 5.0),
                "CCRs {kmh} km/h overlap {overlap}: impact {impact:?} km/h, warning TTC {ttc:?}"
            );
        }
    }
}

#[test]
fn euro_ncap_ccrm_is_green() {
    let mut cases: Vec<(f64, f64)> = (0..=10).map(|i| (30.0 + 5.0 * i as f64, 20.0)).collect();
    cases.push((130.0, 70.0));
    for (ego, target) in cases {
        let (v, vt) = (ego * KMH, target * KMH);
        let mut w = World::new(0.0, v, vec![Car::ahead(1, (v - vt) * 5.0 + 5.0, 0.0, vt)]);
        w.robot = true;
        let impact = w.run(&mut engine(), 20.0);
        eprintln!(
            "CCRm {ego}/{target}: warning TTC {:?}, impact {impact:?}",
            w.fcw_ttc.map(|t| t.0)
        );
        assert!(
            impact.is_none_or(|s| s < 5.0),
            "CCRm {ego}/{target}: impact {impact:?}"
        );
    }
}

/// Sinusoidal lane change of 3.5 m towards the ego lane, peak lateral speed `peak`, starting
/// when the script's trigger fires.
fn lane_change_profile(c: &mut Car, t_since: f64, peak: f64, towards: f64) {
    let duration = 2.0 * 3.5 / peak;
    if t_since < 0.0 || t_since > duration {
        c.vd = 0.0;
        c.ad = 0.0;
        return;
    }
    let phase = std::f64::consts::PI * t_since / duration;
    c.vd = towards * peak * phase.sin().powi(2);
    c.ad = 0.0;
}

#[test]
fn critical_cut_ins_warn_by_point_three_metres_inside() {
    let mut checked = 0;
    // The whole grid in release builds; its corners in debug builds, where one engine step
    // (F's grid search) is some 30 times slower.
    let full = !cfg!(debug_assertions);
    let egos: &[f64] = if full {
        &[60.0, 90.0, 130.0]
    } else {
        &[60.0, 130.0]
    };
    let slowers: &[f64] = if full {
        &[10.0, 30.0, 50.0]
    } else {
        &[10.0, 50.0]
    };
    let peaks: &[f64] = if full {
        &[0.5, 1.0, 2.0, 3.0]
    } else {
        &[0.5, 3.0]
    };
    for &ego_kmh in egos {
        for &slower in slowers {
            for trigger in [10.0, 30.0, 60.0] {
                for &peak in peaks {
                    for side in [1.0, -1.0] {
                        let v = ego_kmh * KMH;
                        let vt = (ego_kmh - slower) * KMH;
                        // Place the target so the free space is `trigger` when the change starts
                        // at t = 1 s.
                        let start_gap = trigger + (v - vt) * 1.0;
                        let mut c = Car::ahead(1, start_gap, side * 3.5, vt);
                        c.script = keep_marker;
                        let mut w = World::new(0.0, v, vec![c]);
                        let mut e = engine();
                        let mut inside_at: Option<(f64, f64, f64)> = None;
                        let mut changing = false;
                        let end = 1.0 + 2.0 * 3.5 / peak + 3.0;
                        while w.t < end {
                            if !changing && w.t >= 1.0 {
                                changing = true;
                            }
                            let t_since = w.t - 1.0;
                            lane_change_profile(&mut w.cars[0], t_since, peak, -side);
                            let snap = w.snapshot();
                            let ego = w.ego_motion();
                            let out = e.step(&ego, Some(&snap), w.now()).clone();
                            if out.cut_in.level == edrf_core::Level::Warning
                                && w.cut_in_at.is_none()
                            {
                                w.cut_in_at = Some(w.t);
                            }
                            let c = w.cars[0];
                            if inside_at.is_none() && c.d.abs() - 0.9 <= 1.75 - 0.3 {
                                let g = w.gap(0);
                                inside_at = Some((w.t, g, v - c.v));
                            }
                            w.advance(0.07);
                        }
                        let Some((t_in, g, u)) = inside_at else {
                            continue;
                        };
                        let ttc = if u > 0.0 { g / u } else { f64::INFINITY };
                        let decel = if u > 0.0 && g > 0.0 {
                            u * u / (2.0 * g)
                        } else {
                            0.0
                        };
                        let critical = g > 0.0 && (ttc < 3.0 || decel > 3.0);
                        if !critical {
                            continue;
                        }
                        checked += 1;
                        let warned = w.cut_in_at;
                        eprintln!(
                            "cut-in {ego_kmh}/{slower}/{trigger}/{peak}/{side}: lead {:?} s",
                            warned.map(|t| t_in - t)
                        );
                        assert!(
                            warned.is_some_and(|t| t <= t_in + 1e-9),
                            "cut-in ego {ego_kmh} slower {slower} trigger {trigger} peak {peak} side {side}: \
                             0.3 m inside at {t_in:.2} s (gap {g:.1} m, TTC {ttc:.2} s), warned {warned:?}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        checked >= if full { 20 } else { 8 },
        "only {checked} critical cases"
    );
}

fn keep_marker(_: f64, _: &mut Car) {}

#[test]
fn faster_cut_in_target_raises_no_warning() {
    for peak in [0.5, 1.5, 3.0] {
        let v = 90.0 * KMH;
        let mut w = World::new(0.0, v, vec![Car::ahead(1, 15.0, 3.5, v + 15.0 * KMH)]);
        let mut e = engine();
        while w.t < 8.0 {
            lane_change_profile(&mut w.cars[0], w.t - 1.0, peak, -1.0);
            let snap = w.snapshot();
            let out = e.step(&w.ego_motion(), Some(&snap), w.now()).clone();
            assert_ne!(
                out.cut_in.level,
                edrf_core::Level::Warning,
                "peak {peak} t {}",
                w.t
            );
            assert_ne!(
                out.fcw.level,
                edrf_core::Level::Warning,
                "peak {peak} t {}",
                w.t
            );
            w.advance(0.07);
        }
    }
}

/// Runs a false-alarm case and asserts no warning at all.
fn silent(name: &str, mut w: World, seconds: f64) {
    w.run(&mut engine(), seconds);
    assert_eq!(
        w.counts[0] + w.counts[2],
        0,
        "{name}: warnings {:?}",
        w.counts
    );
}

fn weave_script(t: f64, c: &mut Car) {
    // ±0.4 m at a 2 s period around the lane centre (the fastest plausible in-lane weave).
    let w = 2.0 * std::f64::consts::PI / 2.0;
    c.vd = 0.4 * w * (w * t).cos();
}

#[test]
fn false_alarm_cases_stay_silent() {
    for kmh in [50.0, 80.0, 130.0] {
        let v = kmh * KMH;
        silent(
            "following 1 s",
            World::new(0.0, v, vec![Car::ahead(1, v * 1.0, 0.0, v)]),
            20.0,
        );
        silent(
            "pulling away",
            World::new(0.0, v, vec![Car::ahead(1, v * 0.8, 0.0, v + 3.0)]),
            20.0,
        );
        for side in [3.5, -3.5] {
            silent(
                "overtaking adjacent",
                World::new(0.0, v, vec![Car::ahead(1, 60.0, side, v - 30.0 * KMH)]),
                15.0,
            );
            silent(
                "parked beside",
                World::new(0.0, v, vec![Car::ahead(1, 100.0, side * 0.9, 0.0)]),
                10.0,
            );
            silent(
                "oncoming neighbour",
                World::new(0.0, v, vec![Car::ahead(1, 150.0, side, -v)]),
                6.0,
            );
            let mut c = Car::ahead(1, 20.0, side, v - 10.0 * KMH);
            c.script = weave_script;
            silent("weaving neighbour", World::new(0.0, v, vec![c]), 10.0);
        }
        silent(
            "between parked cars 4.5 m apart",
            World::new(
                0.0,
                v,
                vec![
                    Car::ahead(1, 80.0, 3.15, 0.0),
                    Car::ahead(2, 80.0, -3.15, 0.0),
                ],
            ),
            8.0,
        );
        let mut plate = Car::ahead(1, 120.0, 0.0, 0.0);
        plate.prob = Some(0.5);
        silent("trench plate", World::new(0.0, v, vec![plate]), 8.0);
    }
    // Every radius and speed in release builds; the extremes in debug builds, where F makes a
    // step some 30 times slower.
    let full = !cfg!(debug_assertions);
    let radii: &[f64] = if full {
        &[250.0, 500.0, 1000.0]
    } else {
        &[250.0, 1000.0]
    };
    let speeds: &[f64] = if full { &[80.0, 100.0] } else { &[100.0] };
    for &radius in radii {
        for side in [3.5, -3.5] {
            for &kmh in speeds {
                let v = kmh * KMH;
                let k: f64 = 1.0 / radius;
                for (gap, dv) in [(30.0, 0.0), (50.0, -20.0 * KMH), (20.0, -10.0 * KMH)] {
                    silent(
                        "adjacent lane on curve",
                        World::new(k, v, vec![Car::ahead(1, gap, side, v + dv)]),
                        8.0,
                    );
                    silent(
                        "adjacent lane on curve (right)",
                        World::new(-k, v, vec![Car::ahead(1, gap, side, v + dv)]),
                        8.0,
                    );
                }
            }
        }
    }
}
