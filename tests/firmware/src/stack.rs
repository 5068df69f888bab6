//! Stack high-water mark: the RAM between the end of the static data and the stack pointer is
//! painted with a pattern at boot, and the lowest overwritten word at the end tells how deep
//! the stack went. The ELF sections give the static RAM; this gives the rest.

use core::ptr;

/// The paint.
const PATTERN: u32 = 0xC0DE_5AFE;
/// Left unpainted below the current stack pointer: the frames of `paint` itself.
const MARGIN: usize = 256;

extern "C" {
    /// cortex-m-rt: the first address after .bss and .uninit.
    static __sheap: u32;
    /// cortex-m-rt: the initial stack pointer (the top of RAM).
    static _stack_start: u32;
}

fn bottom() -> usize {
    ptr::addr_of!(__sheap) as usize
}

fn top() -> usize {
    ptr::addr_of!(_stack_start) as usize
}

/// Paints the free RAM below the current stack pointer.
#[inline(never)]
pub fn paint() {
    let sp = cortex_m::register::msp::read() as usize - MARGIN;
    let mut p = (bottom() + 3) & !3;
    while p < sp {
        // SAFETY: [__sheap, sp − MARGIN) is RAM no static and no live frame uses; the loop
        // writes whole aligned words inside it.
        unsafe { ptr::write_volatile(p as *mut u32, PATTERN) };
        p += 4;
    }
}

/// Bytes of stack used since [`paint`], and the bytes that were available.
pub fn used() -> (usize, usize) {
    let mut p = (bottom() + 3) & !3;
    // SAFETY: reads aligned words of the painted region, which stays mapped RAM.
    while p < top() && unsafe { ptr::read_volatile(p as *const u32) } == PATTERN {
        p += 4;
    }
    (top() - p, top() - bottom())
}
