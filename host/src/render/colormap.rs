//! The colour scale of field pictures: viridis (perceptually uniform, readable in greyscale
//! and by colour-blind readers), on a logarithmic axis because the fields span many decades.

use super::canvas::Rgb;

/// Viridis at 0, 1/8, …, 1 (from matplotlib's table); linear in between.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour at `t` ∈ [0, 1] (clamped).
pub fn viridis(t: f32) -> Rgb {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let lerp = |p: u8, q: u8| (f32::from(p) + (f32::from(q) - f32::from(p)) * f).round() as u8;
    Rgb(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// A logarithmic scale from `max / 10^decades` to `max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogScale {
    /// log10 of the top of the scale.
    pub top: f32,
    /// Decades shown.
    pub decades: f32,
}

impl LogScale {
    /// A scale whose top is `max` (values ≤ 0 or non-finite give a scale at 1).
    pub fn new(max: f32, decades: f32) -> Self {
        let top = if max.is_finite() && max > 0.0 {
            max.log10()
        } else {
            0.0
        };
        Self { top, decades }
    }

    /// Position of `v` on the scale, 0…1; `None` below the bottom (drawn as background).
    pub fn position(&self, v: f32) -> Option<f32> {
        if !(v.is_finite() && v > 0.0) {
            return None;
        }
        let p = (v.log10() - (self.top - self.decades)) / self.decades;
        (p >= 0.0).then(|| p.min(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_of_the_scale() {
        assert_eq!(viridis(0.0), Rgb(68, 1, 84));
        assert_eq!(viridis(1.0), Rgb(253, 231, 37));
        assert_eq!(viridis(f32::NAN), Rgb(68, 1, 84));
    }

    #[test]
    fn log_scale_positions() {
        let s = LogScale::new(100.0, 4.0);
        assert_eq!(s.position(100.0), Some(1.0));
        assert!((s.position(1.0).unwrap() - 0.5).abs() < 1e-6);
        assert_eq!(s.position(0.001), None);
        assert_eq!(s.position(0.0), None);
    }
}
