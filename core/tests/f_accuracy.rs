//! F from the grid search plus refinement against a brute-force maximum on a 0.05 m grid.

mod support;

use edrf_core::risk::EgoRisk;
use edrf_core::{Params, Vec2};
use support::*;

/// One random ego/object configuration: ego speed and curvature, an object anywhere in the
/// grid with one to six modes (straight, curved, lane changes) of 2…13 points.
fn random_case(rng: &mut Rng) -> (edrf_core::field::EgoField, edrf_core::field::ObjectField) {
    let v = rng.uniform(0.0, 40.0);
    let k = if rng.below(3) == 0 {
        0.0
    } else {
        rng.uniform(-0.02, 0.02)
    };
    let e = ego(v, k);
    let pos = Vec2::new(rng.uniform(-15.0, 110.0), rng.uniform(-12.0, 12.0));
    let vrel = Vec2::new(rng.uniform(-v - 5.0, 10.0), rng.uniform(-3.0, 3.0));
    let o = object(pos, vrel);
    let ground = vrel + Vec2::new(v, 0.0);
    let n_modes = 1 + rng.below(6) as usize;
    let mut list = Vec::new();
    for _ in 0..n_modes {
        let kk = rng.uniform(-0.03, 0.03);
        let pts = 2 + rng.below(12) as usize;
        let g = Vec2::new(
            ground.x + rng.uniform(-2.0, 2.0),
            ground.y + rng.uniform(-1.5, 1.5),
        );
        list.push((rng.uniform(0.05, 1.0), curved_path(pos, g, kk, pts)));
    }
    let m = modes(&list);
    let f = field(&o, &m, v);
    (e, f)
}

#[test]
fn grid_f_matches_brute_force() {
    let mut rng = Rng(0x5EED_0001);
    let mut worst = (0.0f32, 0u32);
    let mut worst_pos = (0.0f32, 0u32);
    let mut excluded = 0;
    let mut zero = 0;
    let cases = 1000u32;
    let mut spent = Vec::new();
    for case in 0..cases {
        let (e, o) = random_case(&mut rng);
        let mut er = EgoRisk::new(e, Params::PAPER.negligible_ir);
        let peak = er.risk(&o);
        spent.push(er.last_stats());
        let above = (peak.value * 0.98).max(Params::PAPER.negligible_ir);
        let (b, at, _n, hits) = brute_force(ir_fn(&e, &o), ub_fn(&e, &o), above, 0.05);
        if b <= Params::PAPER.negligible_ir && peak.value == 0.0 {
            zero += 1;
            continue;
        }
        let err = (b - peak.value) / b.max(f32::MIN_POSITIVE);
        if err > worst.0 {
            worst = (err, case);
        }
        assert!(
            err <= 0.01,
            "case {case}: F {} vs brute {} at {:?} (fast at {:?})",
            peak.value,
            b,
            at,
            peak.at
        );
        // The argmax is only defined to 0.25 m when every brute point within 1 % of the maximum
        // lies within 0.25 m of the brute argmax: otherwise two peaks or a flat ridge give
        // points that the 1 % value tolerance cannot tell apart, and the fast argmax (whose
        // value is within 1 %) may legitimately sit anywhere on them.
        let ambiguous = hits
            .iter()
            .any(|&(v, p)| v >= 0.99 * b && (p - at).norm() > 0.25);
        if ambiguous {
            excluded += 1;
            continue;
        }
        let dist = (peak.at - at).norm();
        if dist > worst_pos.0 {
            worst_pos = (dist, case);
        }
        assert!(
            dist <= 0.25,
            "case {case}: argmax {:?} vs brute {:?} (F {} vs {})",
            peak.at,
            at,
            peak.value,
            b
        );
    }
    let n = f64::from(cases);
    let mean = |f: fn(&edrf_core::grid::SearchStats) -> u32| {
        f64::from(spent.iter().map(f).sum::<u32>()) / n
    };
    println!(
        "F search per pair, mean of {cases}: {:.1} evaluations (seeds {:.1}, cells {:.1}, refinement {:.1} over {:.2} starts), {:.1} cell and {:.1} block bounds",
        mean(|s| s.evaluations()),
        mean(|s| s.seed_evals),
        mean(|s| s.cell_evals),
        mean(|s| s.refine_evals),
        mean(|s| s.starts),
        mean(|s| s.cell_bounds),
        mean(|s| s.block_bounds),
    );
    println!(
        "F accuracy over {cases} cases: worst relative shortfall {:.3e} (case {}), worst argmax distance {:.3} m (case {}), {excluded} ambiguous argmax excluded, {zero} with F below the floor",
        worst.0, worst.1, worst_pos.0, worst_pos.1
    );
}
