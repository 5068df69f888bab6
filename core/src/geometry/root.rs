//! The square root without the soft-float library's bit-by-bit method.
//!
//! Stable Rust has no `f32::sqrt` in `core`, and `libm::sqrtf` on thumbv7em-none-eabihf is a
//! generic integer algorithm (about 50 instructions on the firmware rig) although the FPU has
//! a divider. Three Newton steps from an exponent-halving first guess need three divisions
//! and come within 2 ulp of the correctly rounded root. Used where the hot loops take a root
//! per call: the ego arc's projection on a curve and the segment masks' limit.

/// √x: for positive normal x by Newton's method, within 2.4e-7 relative of the correctly
/// rounded root (tested against `libm` below); 0, negatives, subnormals, NaN and ∞ as `libm`.
pub fn sqrt(x: f32) -> f32 {
    if !(f32::MIN_POSITIVE..=f32::MAX).contains(&x) {
        return libm::sqrtf(x);
    }
    // Halving the biased exponent through the bits gives √x within 3.5 %; each Newton step
    // y ← (y + x/y)/2 squares the relative error (3.5e-2 → 6e-4 → 2e-7 → f32 rounding).
    let mut y = f32::from_bits(0x1fbd_1df5 + (x.to_bits() >> 1));
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    0.5 * (y + x / y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_two_ulp_of_libm() {
        let mut worst = 0.0f32;
        let mut x = 1e-30f32;
        while x < 1e30 {
            let (a, b) = (sqrt(x), libm::sqrtf(x));
            worst = worst.max(((a - b) / b).abs());
            x *= 1.000_37;
        }
        for i in 0..100_000 {
            let x = 0.01 + i as f32 * 0.013;
            let (a, b) = (sqrt(x), libm::sqrtf(x));
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst <= 2.4e-7, "worst relative error {worst}");
        assert_eq!(sqrt(0.0), 0.0);
        assert_eq!(sqrt(4.0), 2.0);
        assert!(sqrt(-1.0).is_nan() && sqrt(f32::NAN).is_nan());
        assert_eq!(sqrt(f32::INFINITY), f32::INFINITY);
        assert_eq!(sqrt(1e-40), libm::sqrtf(1e-40));
    }
}
