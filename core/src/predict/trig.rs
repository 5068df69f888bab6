//! Cheap trigonometry for the small per-step angles of path sampling.
//!
//! Every path is walked with a rotation recurrence: one (cos, sin) pair per path instead of one
//! per point. The step angles are small (a 0.5 s step at a lateral acceleration of 8 m/s² and
//! 10 m/s turns by 0.4 rad; road curvature ≤ 0.02/m over a 15 m step gives 0.3 rad), so a short
//! Taylor series is exact to f32 precision there and much cheaper than `libm::sinf`/`cosf`.

/// Below this |angle| the 7th-order series is used: its truncation error, |x|⁹/9! ≈ 1e-9 at
/// 0.5 rad, is under the f32 rounding of the result.
const SERIES_LIMIT: f32 = 0.5;

// Taylor coefficients as reciprocals, so the series costs multiplications only (a float
// division is several times slower on a Cortex-M7, and `x / 6.0` cannot be rewritten as a
// multiplication by the compiler because 1/6 is inexact).
const S3: f32 = -1.0 / 6.0;
const S5: f32 = 1.0 / 120.0;
const S7: f32 = -1.0 / 5040.0;
const C2: f32 = -0.5;
const C4: f32 = 1.0 / 24.0;
const C6: f32 = -1.0 / 720.0;
const C8: f32 = 1.0 / 40320.0;

/// (cos x, sin x).
pub(crate) fn sincos(x: f32) -> (f32, f32) {
    if libm::fabsf(x) < SERIES_LIMIT {
        let x2 = x * x;
        let s = x * (1.0 + x2 * (S3 + x2 * (S5 + x2 * S7)));
        let c = 1.0 + x2 * (C2 + x2 * (C4 + x2 * (C6 + x2 * C8)));
        (c, s)
    } else {
        crate::geometry::trig::sincos(x)
    }
}

/// sin(x)/x, 1 at 0 (the chord of an arc is its length times sinc of half its angle).
pub(crate) fn sinc(x: f32) -> f32 {
    if libm::fabsf(x) < SERIES_LIMIT {
        let x2 = x * x;
        1.0 + x2 * (S3 + x2 * (S5 + x2 * S7))
    } else {
        crate::geometry::trig::sinc(x)
    }
}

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
