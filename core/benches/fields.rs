//! The cost of the building blocks: one ego-field evaluation, one object-field evaluation and
//! F for one (ego, object) pair, on a lead car 40 m ahead with the kinematic predictor's modes.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use edrf_core::field::{EgoField, ObjectField, RiskField};
use edrf_core::mode::Modes;
use edrf_core::predict::{EgoContext, KinematicPredictor, Predictor};
use edrf_core::risk::EgoRisk;
use edrf_core::{Params, Timestamp, Vec2, VehicleParams};

mod scene;

/// The ego field, a cut-in car's field (its predicted modes include a change into the ego
/// lane) and a point between them.
fn pair() -> (EgoField, ObjectField) {
    let t = Timestamp(0);
    let ego = scene::ego(t);
    let vehicle = VehicleParams::PASSENGER_CAR;
    let params = Params::PAPER;
    let mut snap = scene::highway(2, 11, t);
    let obj = &mut snap.objects[1];
    obj.position = Vec2::new(40.0, 3.4);
    obj.velocity_rel = Vec2::new(-5.0, -1.0);
    let ctx = EgoContext::from_motion(&ego, &vehicle).expect("bench ego is valid");
    let mut modes = Modes::new();
    KinematicPredictor::default()
        .predict(obj, &ctx, &mut modes)
        .expect("bench object is valid");
    let field = EgoField::from_motion(&ego, &vehicle, &params).expect("bench ego is valid");
    let object = ObjectField::new(obj, &modes, ego.speed, &params).expect("bench object is valid");
    (field, object)
}

fn fields(c: &mut Criterion) {
    let (ego, object) = pair();
    let p = Vec2::new(38.0, 1.5);
    c.bench_function("ego field value", |b| b.iter(|| ego.value(black_box(p))));
    c.bench_function("object field value", |b| {
        b.iter(|| object.value(black_box(p)))
    });
    let mut risk = EgoRisk::new(ego, Params::PAPER.negligible_ir);
    // Each iteration starts from an empty ego-bound cache, as the first object of a cycle does.
    c.bench_function("F one pair (cold ego cache)", |b| {
        b.iter(|| {
            risk.reset(ego, Params::PAPER.negligible_ir);
            black_box(risk.risk(black_box(&object)))
        })
    });
    c.bench_function("F one pair (warm ego cache)", |b| {
        b.iter(|| black_box(risk.risk(black_box(&object))))
    });
}

criterion_group!(benches, fields);
criterion_main!(benches);
