//! Bounded outputs for full 64-object snapshots, and no panic for adversarial input.

use edrf_core::baseline::Baseline;
use edrf_core::{
    Direction, DynProp, EgoMotion, Engine, Level, Object, ObjectClass, Params, Snapshot, Status,
    Timestamp, Vec2, VehicleParams, MAX_OBJECTS,
};
use proptest::prelude::*;

fn object(id: u8, x: f32, y: f32, vx: f32) -> Object {
    Object {
        id,
        position: Vec2::new(x, y),
        velocity_rel: Vec2::new(vx, 0.0),
        accel_rel: Vec2::ZERO,
        heading: None,
        length: 4.6,
        width: 1.8,
        class: ObjectClass::Car,
        dyn_prop: DynProp::Moving,
        prob_exist: Some(1.0),
        rcs: 10.0,
    }
}

#[test]
fn full_snapshot_reports_every_object_in_order() {
    let mut e = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
    for cycle in 0..3u64 {
        let t = Timestamp::from_millis(1000 + 70 * cycle);
        let mut s = Snapshot::empty(cycle as u16, t);
        for i in 0..MAX_OBJECTS {
            let x = 10.0 + 3.0 * i as f32;
            let y = -20.0 + (i % 11) as f32 * 4.0;
            s.objects
                .push(object(i as u8, x, y, -5.0 + (i % 5) as f32))
                .unwrap();
        }
        let out = e.step(&EgoMotion::new(25.0, 0.02, t), Some(&s), t);
        assert_eq!(out.status, Status::Ok);
        assert_eq!(out.objects.len(), MAX_OBJECTS);
        for (i, r) in out.objects.iter().enumerate() {
            assert_eq!(r.id, i as u8);
            assert!(
                r.why.f.is_finite() && r.why.f >= 0.0,
                "object {i} F {}",
                r.why.f
            );
            assert!(r.why.required_decel.is_finite());
        }
        assert_eq!(e.objects().len(), MAX_OBJECTS);
    }
}

fn arb_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        -300.0f32..300.0,
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(f32::NEG_INFINITY),
        Just(0.0),
        Just(f32::MAX),
        Just(-f32::MAX),
        Just(1e-30),
    ]
}

fn arb_object() -> impl Strategy<Value = Object> {
    (
        any::<u8>(),
        (arb_f32(), arb_f32(), arb_f32(), arb_f32()),
        (arb_f32(), arb_f32(), arb_f32(), arb_f32()),
        prop_oneof![
            Just(None),
            (-1.0f32..2.0).prop_map(Some),
            Just(Some(f32::NAN))
        ],
        prop_oneof![Just(None), arb_f32().prop_map(Some)],
    )
        .prop_map(
            |(id, (x, y, vx, vy), (ax, ay, l, w), prob, heading)| Object {
                id,
                position: Vec2::new(x, y),
                velocity_rel: Vec2::new(vx, vy),
                accel_rel: Vec2::new(ax, ay),
                heading,
                length: l,
                width: w,
                class: ObjectClass::Unknown,
                dyn_prop: DynProp::Unknown,
                prob_exist: prob,
                rcs: 0.0,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(debug_assertions) { 24 } else { 256 }))]

    #[test]
    fn adversarial_snapshots_never_panic(
        objects in proptest::collection::vec(arb_object(), 0..MAX_OBJECTS),
        speed in arb_f32(),
        yaw in arb_f32(),
        steer in prop_oneof![Just(None), arb_f32().prop_map(Some)],
        back in any::<bool>(),
        times in proptest::collection::vec(0u64..10_000_000, 3),
    ) {
        let mut e = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
        let mut b = Baseline::new(VehicleParams::PASSENGER_CAR);
        let mut s = Snapshot::empty(0, Timestamp::from_micros(times[0]));
        for o in &objects {
            s.objects.push(*o).unwrap();
        }
        let ego = EgoMotion {
            speed,
            direction: if back { Direction::Backward } else { Direction::Forward },
            yaw_rate: yaw,
            steering_angle: steer,
            speed_time: Timestamp::from_micros(times[1]),
            yaw_rate_time: Timestamp::from_micros(times[2]),
        };
        for k in 0..2u64 {
            let now = Timestamp::from_micros(times[0] + 70_000 * k);
            let out = e.step(&ego, Some(&s), now);
            prop_assert!(out.objects.len() <= MAX_OBJECTS);
            prop_assert!(out.status == Status::Ok || out.fcw.level == Level::Off);
            prop_assert!(out.status == Status::Ok || out.cut_in.level == Level::Off);
            for r in &out.objects {
                prop_assert!(!r.why.f.is_nan());
                prop_assert!(!r.why.required_decel.is_nan());
            }
            let out = b.step(&ego, Some(&s), now);
            prop_assert!(out.status == Status::Ok || out.fcw.level == Level::Off);
        }
    }
}
