//! The paper's planning case (§IV-C): a lead vehicle decelerates ahead; of nine sampled ego
//! candidates (left lane change / follow / right lane change × accelerate / keep speed /
//! decelerate), decelerating is the safest.

mod support;

use edrf_core::field::EgoField;
use edrf_core::risk::{candidate_risks, CandidateRisk};
use edrf_core::{Params, Path, Vec2, VehicleParams};
use support::*;

#[test]
fn decelerating_candidates_have_the_lowest_f() {
    let params = Params::PAPER;
    let vehicle = VehicleParams::PASSENGER_CAR;
    let v0 = 20.0;
    // Lead 30 m ahead in the ego lane at the ego's speed, braking at 3 m/s²: over 6 s it covers
    // 20·6 − 1.5·36 = 66 m. Its one mode is that braking path at 0.5 s spacing.
    let lead_pos = Vec2::new(30.0, 0.0);
    let mut path = Path::new();
    for i in 0..13 {
        let t = i as f32 * 0.5;
        path.push(Vec2::new(lead_pos.x + v0 * t - 1.5 * t * t, 0.0))
            .unwrap();
    }
    let mut lead = object(lead_pos, Vec2::ZERO);
    lead.accel_rel = Vec2::new(-3.0, 0.0);
    let objects = [field(&lead, &modes(&[(1.0, path)]), v0)];

    // Lateral choice by curvature: an arc that is 3.5 m (one lane) to the side after 60 m,
    // κ = 2·3.5/60². Longitudinal choice by length over t_la = 6 s at ±a: v0·6 + a·18, with the
    // mean speed (length / 6 s) for the virtual mass.
    let k_lc = 2.0 * 3.5 / (60.0 * 60.0);
    let mut cands = Vec::new();
    let mut labels = Vec::new();
    for (lat, k) in [("left", k_lc), ("follow", 0.0), ("right", -k_lc)] {
        for (lon, a) in [("accelerate", 1.0f32), ("keep", 0.0), ("decelerate", -3.0)] {
            let len = v0 * 6.0 + a * 18.0;
            cands.push(EgoField::candidate(k, len, len / 6.0, &vehicle, &params).unwrap());
            labels.push((lat, lon));
        }
    }
    let mut per = [[0.0f32; 1]; 9];
    let mut out = [CandidateRisk::default(); 9];
    candidate_risks(&cands, &objects, params.negligible_ir, &mut per, &mut out);
    for (l, r) in labels.iter().zip(out.iter()) {
        println!("{:>6} {:>10}: F = {:.2}", l.0, l.1, r.f);
    }
    let best = (0..9)
        .min_by(|&a, &b| out[a].f.total_cmp(&out[b].f))
        .unwrap();
    assert_eq!(
        labels[best].1, "decelerate",
        "lowest F is {:?}",
        labels[best]
    );
    // Within every lateral choice the order is decelerate < keep < accelerate.
    for lat in 0..3 {
        let (acc, keep, dec) = (out[lat * 3].f, out[lat * 3 + 1].f, out[lat * 3 + 2].f);
        assert!(
            dec < keep && keep < acc,
            "{}: {dec} {keep} {acc}",
            labels[lat * 3].0
        );
        assert_eq!(per[lat * 3][0], acc);
        assert_eq!(out[lat * 3].object, Some(0));
    }
}
