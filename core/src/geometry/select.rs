//! Minimum and maximum by compare-and-select, for the hot loops of the F search.
//!
//! `f32::max`/`min`/`clamp` follow IEEE maxNum (a NaN operand yields the other one). The
//! thumbv7em-none-eabihf FPU (FPv4-SP) has no VMAXNM, so each of them costs about 13
//! instructions on the Cortex-M7 against 5 for a compare and select (measured on the
//! firmware rig, `docs/timing.md`). Every input of the search is validated finite before it
//! gets here, so maxNum's NaN rule is never needed. With a NaN `a` these return `b`; with a
//! NaN `b` they return NaN, which makes every bound comparison false, so nothing is culled
//! on its strength: a NaN can only cost work, never a wrong F.

/// The larger of `a` and `b`.
#[inline(always)]
pub fn max(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b`.
#[inline(always)]
pub fn min(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `x` if positive, else 0.
#[inline(always)]
pub fn pos(x: f32) -> f32 {
    max(x, 0.0)
}

/// `x` limited to `lo ..= hi` (`lo ≤ hi`; no assertion, so no panic path).
#[inline(always)]
pub fn clamp(x: f32, lo: f32, hi: f32) -> f32 {
    min(max(x, lo), hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agree_with_std_on_finite_values() {
        let vals = [-3.5f32, -0.0, 0.0, 1e-30, 2.0, 7.25, f32::MAX, f32::MIN];
        for &a in &vals {
            for &b in &vals {
                assert_eq!(max(a, b), a.max(b), "max {a} {b}");
                assert_eq!(min(a, b), a.min(b), "min {a} {b}");
            }
            assert_eq!(clamp(a, -1.0, 1.0), a.clamp(-1.0, 1.0));
            assert_eq!(pos(a), a.max(0.0));
        }
    }
}
