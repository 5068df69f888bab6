//! Small helpers of path sampling: cheap trigonometry, rotation, counts, the logistic.
//!
//! Every path is walked with a rotation recurrence: one (cos, sin) pair per path instead of one
//! per point. The sine and cosine are the core's float-only ones (`geometry::trig`: Taylor
//! kernels after a Cody–Waite reduction), much cheaper than `libm::sinf`/`cosf`, which reduce
//! in `f64` (software on the Cortex-M7).

pub(crate) use crate::geometry::trig::{sinc, sincos};

/// ⌈x⌉ clamped to 1…`max` (NaN gives 1), without `libm::ceilf`: the values are small
/// segment counts, so the float-to-integer conversion is exact.
pub(crate) fn ceil_count(x: f32, max: usize) -> usize {
    if x.is_nan() || x <= 1.0 {
        return 1;
    }
    if x >= max as f32 {
        return max.max(1);
    }
    let n = x as usize;
    if (n as f32) < x {
        n + 1
    } else {
        n
    }
}

/// `v` rotated by the angle whose (cos, sin) is `cs`.
pub(crate) fn rotate(v: crate::Vec2, cs: (f32, f32)) -> crate::Vec2 {
    crate::Vec2::new(cs.0 * v.x - cs.1 * v.y, cs.1 * v.x + cs.0 * v.y)
}

/// The logistic function 1/(1 + e^(−x)), with the argument clamped so `expf` never overflows.
pub(crate) fn logistic(x: f32) -> f32 {
    1.0 / (1.0 + libm::expf(-x.clamp(-40.0, 40.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_matches_libm() {
        let mut x = -0.49f32;
        while x < 0.5 {
            let (c, s) = sincos(x);
            assert!((c - libm::cosf(x)).abs() < 2e-7, "cos {x}");
            assert!((s - libm::sinf(x)).abs() < 2e-7, "sin {x}");
            if x != 0.0 {
                assert!((sinc(x) - libm::sinf(x) / x).abs() < 2e-7, "sinc {x}");
            }
            x += 0.01;
        }
        assert_eq!(sinc(0.0), 1.0);
        assert!((logistic(0.0) - 0.5).abs() < 1e-7);
        assert_eq!(logistic(1e30), 1.0);
        assert!(logistic(-1e30) < 1e-17);
        assert_eq!(ceil_count(2.0, 12), 2);
        assert_eq!(ceil_count(2.01, 12), 3);
        assert_eq!(ceil_count(0.3, 12), 1);
        assert_eq!(ceil_count(f32::NAN, 12), 1);
        assert_eq!(ceil_count(f32::INFINITY, 12), 12);
        assert_eq!(ceil_count(11.5, 12), 12);
        assert_eq!(ceil_count(12.5, 12), 12);
    }
}
