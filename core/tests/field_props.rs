//! Properties of the fields and of F over random scenes.

mod support;

use edrf_core::field::{EgoField, ObjectField, RiskField};
use edrf_core::geometry::Arc;
use edrf_core::risk::{object_pair_risk, EgoRisk};
use edrf_core::{EgoMotion, Params, Path, Timestamp, Vec2, VehicleParams};
use proptest::prelude::*;
use support::*;

fn rot(p: Vec2, a: f32) -> Vec2 {
    p.rotated(a)
}

fn scene(x: f32, y: f32, vx: f32, vy: f32, k: f32, n: usize, ego_v: f32) -> ObjectField {
    let o = object(Vec2::new(x, y), Vec2::new(vx, vy));
    let g = Vec2::new(vx + ego_v, vy);
    let m = modes(&[
        (0.6, curved_path(o.position, g, k, n)),
        (0.4, curved_path(o.position, g, -k, n)),
    ]);
    field(&o, &m, ego_v)
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(48) })]

    /// IR_ij = IR_ji everywhere (eq. 10 is a product), and F_ij = F_ji exactly.
    #[test]
    fn ir_and_f_are_symmetric(x in 0.0f32..80.0, y in -8.0f32..8.0, vx in -15.0f32..5.0, vy in -2.0f32..2.0,
                              px in -10.0f32..100.0, py in -10.0f32..10.0) {
        let a = scene(10.0, 0.0, -5.0, 0.0, 0.0, 13, 20.0);
        let b = scene(x, y, vx, vy, 0.01, 9, 20.0);
        let p = Vec2::new(px, py);
        prop_assert_eq!(a.value(p) * b.value(p), b.value(p) * a.value(p));
        let fab = object_pair_risk(&a, &b, 1e-6).value;
        let fba = object_pair_risk(&b, &a, 1e-6).value;
        prop_assert_eq!(fab.to_bits(), fba.to_bits(), "F_ab {} F_ba {}", fab, fba);
    }

    /// Both cross-sections decay away from the path: the ego's Laplace in |d| at fixed s,
    /// each mode's Gaussian in d along the normal of a straight mode.
    #[test]
    fn fields_decay_along_d(s in 1.0f32..100.0, d in 0.0f32..10.0, dd in 0.01f32..5.0, k in -0.01f32..0.01) {
        let e = ego(20.0, k);
        let arc = *e.arc();
        let t = arc.tangent_at(s);
        let n = Vec2::new(-t.y, t.x);
        let base = arc.point_at(s);
        for sign in [1.0f32, -1.0] {
            let near_v = e.drp(base + n * (sign * d));
            let far_v = e.drp(base + n * (sign * (d + dd)));
            prop_assert!(far_v <= near_v, "ego: {} at d={} vs {} at d={}", near_v, d, far_v, d + dd);
        }
        let o = object(Vec2::ZERO, Vec2::new(-5.0, 0.0));
        let mut p = Path::new();
        p.push(Vec2::new(0.0, 0.0)).unwrap();
        p.push(Vec2::new(120.0, 0.0)).unwrap();
        let f = field(&o, &modes(&[(1.0, p)]), 20.0);
        // Beyond the footprint (x > 2.25 + margin) only the mode contributes.
        let x = 5.0 + s;
        prop_assert!(f.drp_modes(Vec2::new(x, d + dd)) <= f.drp_modes(Vec2::new(x, d)));
    }

    /// Translating and rotating the whole scene (ego arc, object, modes and the query point)
    /// leaves every field value and IR unchanged up to f32 rounding.
    #[test]
    fn fields_are_invariant_to_rigid_motion(tx in -50.0f32..50.0, ty in -50.0f32..50.0, ang in -3.1f32..3.1,
                                            k in -0.02f32..0.02, px in -5.0f32..90.0, py in -8.0f32..8.0,
                                            ox in 5.0f32..60.0, oy in -6.0f32..6.0) {
        let params = Params::PAPER;
        let v = VehicleParams::PASSENGER_CAR;
        let e0 = EgoField::candidate(k, 120.0, 20.0, &v, &params).unwrap();
        let arc1 = Arc::new(Vec2::new(tx, ty), ang, k, 120.0).unwrap();
        let e1 = EgoField::new(arc1, e0.reach(), e0.steering(), e0.mass(), &params.ego).unwrap();
        let tr = |p: Vec2| rot(p, ang) + Vec2::new(tx, ty);
        let o0 = object(Vec2::new(ox, oy), Vec2::new(-5.0, 0.5));
        let g0 = Vec2::new(15.0, 0.5);
        let path0 = curved_path(o0.position, g0, 0.01, 13);
        let mut o1 = o0;
        o1.position = tr(o0.position);
        // The ground velocity is the object's own heading source: rotate it as well and keep
        // the ego speed's contribution out of it by giving both the same ground speed.
        o1.heading = Some(libm::atan2f(g0.y, g0.x) + ang);
        let mut o0h = o0;
        o0h.heading = Some(libm::atan2f(g0.y, g0.x));
        let path1: Path = path0.iter().map(|&p| tr(p)).collect();
        let f0 = field(&o0h, &modes(&[(1.0, path0)]), 20.0);
        let f1 = field(&o1, &modes(&[(1.0, path1)]), 20.0);
        // M depends on ground speed only; the rotated relative velocity changes it, so compare
        // DRP (the geometry) and IR scaled by the masses.
        let p = Vec2::new(px, py);
        let (a, b) = (f0.drp(p), f1.drp(tr(p)));
        prop_assert!((a - b).abs() <= 1e-3 * a.max(b) + 1e-6, "object DRP {} vs {}", a, b);
        let (a, b) = (e0.value(p), e1.value(tr(p)));
        prop_assert!((a - b).abs() <= 1e-3 * a.max(b) + 1e-4, "ego {} vs {}", a, b);
        let (a, b) = (e0.value(p) * f0.drp(p), e1.value(tr(p)) * f1.drp(tr(p)));
        prop_assert!((a - b).abs() <= 2e-3 * a.max(b) + 1e-4, "IR {} vs {}", a, b);
    }

    /// No NaN or infinity anywhere for any finite input: zero speed, zero steering, coincident
    /// points, huge magnitudes. Inputs the model refuses come back as typed errors.
    #[test]
    fn no_nan_for_finite_input(v in prop_oneof![Just(0.0f32), 0.0f32..100.0, Just(1e30f32)],
                               yaw in prop_oneof![Just(0.0f32), -6.0f32..6.0, Just(-1e30f32)],
                               x in prop_oneof![-1e6f32..1e6, -200.0f32..200.0, Just(0.0f32)],
                               y in prop_oneof![-1e6f32..1e6, -20.0f32..20.0],
                               vx in -300.0f32..300.0, vy in -300.0f32..300.0,
                               size in prop_oneof![Just(0.0f32), 0.0f32..100.0, Just(1e30f32)],
                               step in prop_oneof![Just(0.0f32), 0.0f32..50.0, Just(1e5f32)],
                               px in -1e4f32..1e4, py in -1e4f32..1e4) {
        let params = Params::PAPER;
        let ego_m = EgoMotion::new(v, yaw, Timestamp(0));
        let e = match EgoField::from_motion(&ego_m, &VehicleParams::PASSENGER_CAR, &params) {
            Ok(e) => e,
            Err(_) => EgoField::candidate(0.0, 0.0, 0.0, &VehicleParams::PASSENGER_CAR, &params).unwrap(),
        };
        let mut o = object(Vec2::new(x, y), Vec2::new(vx, vy));
        o.length = size;
        o.width = size;
        let mut path = Path::new();
        for i in 0..13 {
            // step 0 makes every point coincide.
            let _ = path.push(Vec2::new(x + step * i as f32, y));
        }
        let m = modes(&[(1.0, path.clone()), (0.0, path)]);
        if let Ok(f) = ObjectField::new(&o, &m, e.reach() / 6.0, &params) {
            let p = Vec2::new(px, py);
            for val in [f.value(p), e.value(p), f.upper_bound_segments(p, 0.7), e.upper_bound(p, 0.7)] {
                prop_assert!(val.is_finite() && val >= 0.0, "value {}", val);
            }
            let mut er = EgoRisk::new(e, params.negligible_ir);
            let pk = er.risk(&f);
            prop_assert!(pk.value.is_finite() && pk.value >= 0.0 && pk.at.is_finite());
            let pp = object_pair_risk(&f, &f, params.negligible_ir);
            prop_assert!(pp.value.is_finite() && pp.at.is_finite());
        }
    }

    /// The same inputs give bit-identical F, with a fresh or a warm ego cache.
    #[test]
    fn repeated_runs_are_bit_identical(x in -10.0f32..100.0, y in -10.0f32..10.0, vx in -20.0f32..5.0, k in -0.02f32..0.02) {
        let f = scene(x, y, vx, 0.3, k, 13, 25.0);
        let e = ego(25.0, k * 0.5);
        let a = EgoRisk::new(e, 1e-6).risk(&f);
        let mut warm = EgoRisk::new(e, 1e-6);
        let _ = warm.risk(&scene(30.0, 0.0, -3.0, 0.0, 0.0, 13, 25.0));
        let b = warm.risk(&f);
        let c = EgoRisk::new(e, 1e-6).risk(&f);
        prop_assert_eq!(a.value.to_bits(), b.value.to_bits());
        prop_assert_eq!(a.value.to_bits(), c.value.to_bits());
        prop_assert_eq!(a.at.x.to_bits(), c.at.x.to_bits());
        prop_assert_eq!(a.at.y.to_bits(), c.at.y.to_bits());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(2000) })]

    /// The bounds the culling relies on really are upper bounds: no point of a disc exceeds
    /// its bound (ego, object box, object segments, log-domain).
    #[test]
    fn bounds_bound(cx in -20.0f32..120.0, cy in -16.0f32..16.0, r in 0.05f32..3.0, u in 0.0f32..1.0, w in 0.0f32..6.3,
                    k in -0.03f32..0.03, ox in -10.0f32..90.0, oy in -8.0f32..8.0) {
        let e = ego(22.0, k);
        let f = scene(ox, oy, -6.0, 0.8, 0.02, 13, 22.0);
        let c = Vec2::new(cx, cy);
        let p = c + Vec2::new(libm::cosf(w), libm::sinf(w)) * (r * libm::sqrtf(u));
        let ve = e.value(p);
        let vo = f.value(p);
        prop_assert!(ve <= e.upper_bound(c, r) * 1.0001 + 1e-9, "ego {} > bound {}", ve, e.upper_bound(c, r));
        prop_assert!(vo <= f.upper_bound_box(c, r) * 1.0001 + 1e-9);
        prop_assert!(vo <= f.upper_bound_segments(c, r) * 1.0001 + 1e-9);
        let lb = f.ln_upper_bound(c, r, f32::NEG_INFINITY);
        prop_assert!(vo <= libm::expf(lb) * 1.0001 + 1e-9, "object {} > ln bound {}", vo, libm::expf(lb));
        let masks = f.segment_masks(c, r);
        prop_assert_eq!(f.value_masked(p, &masks).to_bits(), vo.to_bits());
    }
}
