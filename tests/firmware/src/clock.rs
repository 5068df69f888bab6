//! Instruction-derived cost readings from SysTick under `qemu -icount`.
//!
//! qemu does not model the DWT cycle counter (CYCCNT reads 0, checked in `calibrate`), so the
//! only repeatable clock is SysTick. Under `-icount shift=N` each instruction advances virtual
//! time by 2^N ns; SysTick with CLKSOURCE = processor clock runs from the mps2 SYSCLK, 25 MHz
//! in qemu, so one tick is 40 ns: 40 instructions at shift=0. `calibrate` measures that ratio
//! on a loop of known length instead of trusting this comment.

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;

/// SysTick is 24 bits wide; the full reload makes one period 16,777,216 ticks (≈ 671 M
/// instructions at shift=0), far longer than any measured window, so at most one wrap
/// happens inside a window and modular subtraction undoes it.
const RELOAD: u32 = 0x00FF_FFFF;

/// A free-running SysTick used as a stopwatch.
pub struct Clock {
    _syst: SYST,
}

impl Clock {
    /// Starts SysTick from the processor clock and waits for its first reload: qemu reports a
    /// current value of 0 until then, which would make the first window read as a wrap.
    pub fn start(mut syst: SYST) -> Self {
        syst.disable_interrupt();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_counter();
        while SYST::get_current() == 0 {}
        Self { _syst: syst }
    }

    /// The current tick reading (counts down).
    #[inline(always)]
    pub fn now(&self) -> u32 {
        SYST::get_current()
    }

    /// Ticks elapsed from `earlier` to `later` (both from [`Clock::now`]), across at most one
    /// reload.
    pub fn elapsed(earlier: u32, later: u32) -> u32 {
        earlier.wrapping_sub(later) & RELOAD
    }

    /// Runs `f` and returns its result with the ticks it took.
    #[inline(always)]
    pub fn measure<R>(&self, f: impl FnOnce() -> R) -> (R, u32) {
        let t0 = self.now();
        let r = f();
        let t1 = self.now();
        (r, Self::elapsed(t0, t1))
    }
}
