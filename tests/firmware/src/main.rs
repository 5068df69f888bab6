//! The edrf core on an emulated Cortex-M7 (qemu `mps2-an500`), wired the way an ECU
//! integrator would wire it: CAN frames → `edrf_can::Assembler` → `edrf_core::Engine::step`
//! → `edrf_can::output::WarningEncoder`.
//!
//! It replays the embedded fixtures, prints each warning event through semihosting in the
//! same terms as the host's `edrf replay --format jsonl`, measures the instruction-derived
//! cost of every `Engine::step` (see `clock` for why SysTick and what a tick is worth), and
//! steps a worst-case scene. run.sh parses the output; docs/timing.md lists the line formats.
#![no_std]
#![no_main]

mod calibrate;
mod clock;
mod config;
mod frames;
mod primitives;
mod replay;
mod stack;
mod stats;
mod worst;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use edrf_core::Engine;
use static_cell::StaticCell;

include!(concat!(env!("OUT_DIR"), "/scenarios.rs"));

/// The warning engine's state.
static ENGINE: StaticCell<Engine> = StaticCell::new();

#[entry]
fn main() -> ! {
    let Some(cp) = cortex_m::Peripherals::take() else {
        hprintln!("FAIL peripherals already taken");
        debug::exit(debug::EXIT_FAILURE);
        halt()
    };
    stack::paint();
    let clock = clock::Clock::start(cp.SYST);
    let cal = calibrate::run(&clock);
    let per = cal.insns_per_tick;
    let mut ok = true;
    // One engine for the whole run, in a static as an ECU keeps it (80 KB): built in place by
    // `init_with`, restarted per scene with `Engine::reset`, never on the stack.
    let engine: &'static mut Engine = ENGINE.init_with(|| {
        Engine::with_config(config::vehicle(), edrf_core::Params::PAPER, config::warn())
    });

    for &(name, table) in SCENARIOS {
        let mut r = replay::run(name, table, &clock, engine);
        for (i, c) in r.costs.recorded().iter().enumerate() {
            hprintln!("COST {} step={} ticks={}", name, i, c);
        }
        let p50 = r.costs.p50();
        hprintln!(
            "SCENARIO {} steps={} events={} frames_sent={} p50_ticks={} max_ticks={} p50_insns={} max_insns={} max_units={} incomplete={} unrecorded={} corrupt={}",
            name,
            r.costs.steps(),
            r.events,
            r.frames_sent,
            p50,
            r.costs.max(),
            p50 * per,
            r.costs.max() * per,
            r.max_units,
            r.incomplete,
            r.costs.dropped(),
            r.corrupt
        );
        ok &= r.corrupt == 0 && r.costs.steps() > 0;
    }

    primitives::run(&clock, per);
    let worst = worst::run(&clock, engine, per);
    hprintln!(
        "WORSTCASE objects=64 modes=6x{} ticks={} insns={}",
        edrf_core::MAX_PATH_POINTS,
        worst,
        worst.saturating_mul(per)
    );
    let (stack_used, stack_free) = stack::used();
    hprintln!(
        "SIZES engine={} assembler={} snapshot={} outputs={} encoder={}",
        core::mem::size_of::<edrf_core::Engine>(),
        core::mem::size_of::<edrf_can::assemble::Assembler>(),
        core::mem::size_of::<edrf_core::Snapshot>(),
        core::mem::size_of::<edrf_core::Outputs>(),
        core::mem::size_of::<edrf_can::output::WarningEncoder>()
    );
    hprintln!("STACK used={} available={}", stack_used, stack_free);
    hprintln!("DONE {}", if ok { "ok" } else { "failed" });
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    halt()
}

/// After `debug::exit` qemu has already quit; on hardware without a debugger attached the
/// core sleeps instead of spinning.
fn halt() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}

/// A panic on target is a test failure: say where, and stop qemu with a failing status so
/// run.sh cannot mistake it for a finished run.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("PANIC {}", info);
    debug::exit(debug::EXIT_FAILURE);
    halt()
}
