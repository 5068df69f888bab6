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

/// A window of stack below the caller's frame, painted so that [`Window::depth`] can tell how
/// deep one call below it went: the stack one `Engine::step` needs, apart from the rig's.
pub struct Window {
    /// The stack pointer when painted (the frames above it are the caller's).
    sp: usize,
    /// The lowest painted address.
    low: usize,
}

impl Window {
    /// Paints `bytes` of free stack below the current stack pointer (less [`MARGIN`], the
    /// frame of this function), clipped to the free RAM.
    #[inline(never)]
    pub fn paint(bytes: usize) -> Self {
        let sp = cortex_m::register::msp::read() as usize;
        let high = (sp - MARGIN) & !3;
        let low = high.saturating_sub(bytes).max((bottom() + 3) & !3);
        let mut p = low;
        while p < high {
            // SAFETY: [low, sp − MARGIN) lies between the end of the statics and the live
            // frames (clipped to __sheap above), so no static and no live frame uses it;
            // the loop writes whole aligned words inside it.
            unsafe { ptr::write_volatile(p as *mut u32, PATTERN) };
            p += 4;
        }
        Self { sp, low }
    }

    /// Bytes below the painting stack pointer written since [`Window::paint`]: the depth the
    /// calls made after it reached. A depth beyond the window reads as the whole window.
    pub fn depth(&self) -> usize {
        let mut p = self.low;
        // SAFETY: reads aligned words of the painted window, which stays mapped RAM.
        while p < self.sp && unsafe { ptr::read_volatile(p as *const u32) } == PATTERN {
            p += 4;
        }
        self.sp - p
    }
}
