//! What the maths library costs on this target, per call: the numbers behind the core's own
//! float-only sine, cosine, arctangent and root (`edrf_core::geometry`) and behind the F
//! search's avoidance of square roots and exponentials in its bounds (docs/timing.md).

use core::hint::black_box;
use cortex_m_semihosting::hprintln;

use crate::clock::Clock;

/// Calls per measurement.
const CALLS: u32 = 1000;

/// Instructions per call of `f`, less the loop's own (measured with the identity).
fn per_call(clock: &Clock, insns_per_tick: u32, f: impl Fn(f32) -> f32) -> u32 {
    let run = |g: &dyn Fn(f32) -> f32| {
        let mut acc = 0.0f32;
        let t0 = clock.now();
        for i in 0..CALLS {
            acc += g(black_box(0.37 + i as f32 * 0.013));
        }
        let t1 = clock.now();
        black_box(acc);
        Clock::elapsed(t0, t1) * insns_per_tick
    };
    let empty = run(&|x| x);
    run(&f).saturating_sub(empty) / CALLS
}

/// Prints one `PRIM` line per function.
pub fn run(clock: &Clock, insns_per_tick: u32) {
    let table: [(&str, &dyn Fn(f32) -> f32); 6] = [
        ("libm::sqrtf", &libm::sqrtf),
        ("libm::expf", &|x| libm::expf(-x)),
        ("libm::logf", &libm::logf),
        ("libm::atan2f", &|x| libm::atan2f(x, 1.3)),
        ("libm::sinf", &libm::sinf),
        ("libm::cosf", &libm::cosf),
    ];
    for (name, f) in table {
        hprintln!(
            "PRIM {} insns_per_call={}",
            name,
            per_call(clock, insns_per_tick, f)
        );
    }
}
