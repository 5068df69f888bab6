//! Works out, on the running emulator, how many instructions one SysTick tick stands for.
//!
//! A loop of `subs; bne` executes exactly two instructions per iteration, so the difference
//! between two loop lengths gives the instructions-per-tick ratio free of the fixed cost of
//! the reading itself.

use core::arch::asm;

use cortex_m_semihosting::hprintln;

use crate::clock::Clock;

/// Loop lengths measured; their difference is 2 × 900,000 = 1.8 M instructions (45,000 ticks
/// at 40 instructions/tick), so one tick of quantisation is 0.002 %.
const SHORT: u32 = 100_000;
const LONG: u32 = 1_000_000;

/// Executes `2 × n` instructions (plus a constant set-up).
#[inline(never)]
fn spin(n: u32) {
    // SAFETY: a register-only countdown loop; touches no memory and no stack.
    unsafe {
        asm!(
            "1:",
            "subs {0}, {0}, #1",
            "bne 1b",
            inout(reg) n => _,
            options(nomem, nostack),
        );
    }
}

/// The result of the calibration.
pub struct Calibration {
    /// Instructions per SysTick tick, rounded to the nearest integer.
    pub insns_per_tick: u32,
}

/// Measures the ratio and prints it (`CAL ...`) for run.sh to check.
pub fn run(clock: &Clock) -> Calibration {
    let ((), empty_ticks) = clock.measure(|| ());
    let ((), short) = clock.measure(|| spin(SHORT));
    let ((), long) = clock.measure(|| spin(LONG));
    let insns = 2 * (LONG - SHORT);
    let ticks = long - short;
    let insns_per_tick = (insns + ticks / 2) / ticks.max(1);
    // DWT CYCCNT is read only to document that qemu leaves it at 0.
    let dwt_cyccnt = cortex_m::peripheral::DWT::cycle_count();
    hprintln!(
        "CAL loop_insns={} ticks={} insns_per_tick={} empty_ticks={} short_ticks={} long_ticks={} dwt_cyccnt={}",
        insns,
        ticks,
        insns_per_tick,
        empty_ticks,
        short,
        long,
        dwt_cyccnt
    );
    Calibration { insns_per_tick }
}
