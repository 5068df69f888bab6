//! A full `Engine::step` (gate, prediction, fields, F per object, warnings) on highway scenes
//! of 1, 8, 16, 32 and 64 objects. docs/performance.md fits the slope per object.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use edrf_core::{Engine, Params, Timestamp, VehicleParams};

mod scene;

/// Radar cycle, µs (the ARS408 sends a snapshot every 70 ms or so).
const CYCLE_US: u64 = 70_000;

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine step");
    for n in [1usize, 8, 16, 32, 64] {
        let mut engine = Engine::new(VehicleParams::PASSENGER_CAR, Params::PAPER);
        let mut now = Timestamp(1_000_000);
        let mut snap = scene::highway(n, 7, now);
        let mut ego = scene::ego(now);
        // A few cycles first, so the debounce and ego-acceleration state are those of a
        // running engine.
        for _ in 0..5 {
            engine.step(&ego, Some(&snap), now);
            now = Timestamp(now.0 + CYCLE_US);
            snap.time = now;
            ego.speed_time = now;
            ego.yaw_rate_time = now;
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                now = Timestamp(now.0 + CYCLE_US);
                snap.time = now;
                ego.speed_time = now;
                ego.yaw_rate_time = now;
                black_box(
                    engine
                        .step(black_box(&ego), Some(black_box(&snap)), now)
                        .cycle,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
