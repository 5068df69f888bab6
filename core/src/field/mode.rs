//! One mode's Gaussian tube (paper §III-B, eqs. 1–3): DRP = a(s)·exp(−d²/(2σ(s)²)),
//! a(s) = q(s − s_pt)², σ(s) = (b + k·κ̄)·s + c.

use crate::capacity::MAX_PATH_POINTS;
use crate::error::{InputError, Quantity};
use crate::geometry::{PathFrame, Vec2};
use crate::mode::Mode;
use crate::params::ObjectFieldParams;

/// A mode prepared for evaluation: its path frame, normalised probability and the constants
/// of its cross-section.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ModeField {
    frame: PathFrame,
    probability: f32,
    kappa_mean: f32,
    q: f32,
    /// b + k·κ̄.
    slope: f32,
    c: f32,
    /// ln(p·a(s_j)) per segment start (−∞ where a = 0), for the bounds.
    ln_a: [f32; MAX_PATH_POINTS],
    /// 1/(2σ(s_{j+1})²) per segment.
    inv2s2: [f32; MAX_PATH_POINTS],
    /// ln(p·a(0)) and 1/(2σ(s_pt)²), the whole-path bound.
    ln_peak: f32,
    inv2s2_max: f32,
}

impl ModeField {
    /// Prepares `mode` (index `index`, for errors) with its already normalised
    /// `probability`.
    pub fn new(
        mode: &Mode,
        probability: f32,
        index: u8,
        p: &ObjectFieldParams,
    ) -> Result<ModeField, InputError> {
        let frame = PathFrame::new(&mode.path, index)?;
        let kappa_mean = mean_abs_curvature(&frame);
        let mut m = ModeField {
            frame,
            probability,
            kappa_mean,
            q: p.q,
            slope: p.b + p.k * kappa_mean,
            c: p.c,
            ln_a: [f32::NEG_INFINITY; MAX_PATH_POINTS],
            inv2s2: [0.0; MAX_PATH_POINTS],
            ln_peak: f32::NEG_INFINITY,
            inv2s2_max: 0.0,
        };
        let s_at = *m.frame.arc_lengths_array();
        let nseg = m.frame.len().saturating_sub(1);
        for (j, w) in s_at.windows(2).enumerate().take(nseg) {
            let a = m.probability * m.height(w[0]);
            let sg = m.width(w[1]);
            if let (Some(la), Some(is)) = (m.ln_a.get_mut(j), m.inv2s2.get_mut(j)) {
                *la = if a > 0.0 {
                    libm::logf(a)
                } else {
                    f32::NEG_INFINITY
                };
                *is = 1.0 / (2.0 * sg * sg);
            }
        }
        let peak = m.peak();
        m.ln_peak = if peak > 0.0 {
            libm::logf(peak)
        } else {
            f32::NEG_INFINITY
        };
        let sg = m.width(m.frame.length());
        m.inv2s2_max = 1.0 / (2.0 * sg * sg);
        Ok(m)
    }

    /// The prepared path.
    pub fn frame(&self) -> &PathFrame {
        &self.frame
    }
    /// Normalised probability p_i.
    pub fn probability(&self) -> f32 {
        self.probability
    }
    /// κ̄, 1/m: total absolute turning over length (see [`mean_abs_curvature`]).
    pub fn mean_curvature(&self) -> f32 {
        self.kappa_mean
    }
    /// s_pt, m.
    pub fn length(&self) -> f32 {
        self.frame.length()
    }
    /// Height a(s) = q(s − s_pt)².
    pub fn height(&self, s: f32) -> f32 {
        let u = s - self.frame.length();
        self.q * u * u
    }
    /// Width σ(s) = (b + k·κ̄)·s + c.
    pub fn width(&self, s: f32) -> f32 {
        self.slope * s + self.c
    }

    /// p_i·DRP_i at `p`, with the nearest-point projection clamped at both ends.
    ///
    /// Behind the start the clamp gives s = 0 and d = distance to the start point: the
    /// cross-section at s = 0 swept round the start, a cap that falls off with width c. The
    /// paper's a(s) = q(s − s_pt)² at s < 0 would grow backwards without bound; it is never
    /// evaluated (`docs/deviations.md`, "No backward leak"). Beyond the end a(s_pt) = 0. A
    /// zero-length path has a ≡ 0.
    pub fn weighted_drp(&self, p: Vec2) -> f32 {
        self.weighted_drp_masked(p, self.frame.all_segments())
    }

    /// ln(p_i·a(s_j)) at point `j` of the path (−∞ at the end and past it).
    pub fn ln_weighted_height(&self, j: usize) -> f32 {
        self.ln_a.get(j).copied().unwrap_or(f32::NEG_INFINITY)
    }

    /// [`ModeField::weighted_drp`] with the projection restricted to the segments in `mask`
    /// (exact for points of the disc the mask was made for).
    pub fn weighted_drp_masked(&self, p: Vec2, mask: u16) -> f32 {
        let pr = self.frame.project_masked(p, mask);
        let sg = self.width(pr.s);
        self.probability * self.height(pr.s) * libm::expf(-pr.d2 / (2.0 * sg * sg))
    }

    /// The largest p_i·DRP_i anywhere: p_i·a(0) = p_i·q·s_pt².
    pub fn peak(&self) -> f32 {
        self.probability * self.height(0.0)
    }

    /// An upper bound of p_i·DRP_i over the disc of radius `r` around `c`, from the path's
    /// box: every point of the disc is at least dist(c, box) − r from the path, a(s) ≤ a(0)
    /// and σ(s) ≤ σ(s_pt).
    pub fn upper_bound_box(&self, c: Vec2, r: f32) -> f32 {
        let peak = self.peak();
        if peak <= 0.0 {
            return 0.0;
        }
        let dmin = (libm::sqrtf(self.frame.bbox().dist2(c)) - r).max(0.0);
        let sg = self.width(self.frame.length());
        peak * libm::expf(-dmin * dmin / (2.0 * sg * sg))
    }

    /// A tighter upper bound over the same disc, segment by segment.
    ///
    /// Proof: a point z of the disc whose nearest path point lies on segment j has
    /// s ∈ [s_j, s_{j+1}] and d = dist(z, segment j) ≥ dist(c, segment j) − r. On that range
    /// a(s) ≤ a(s_j) (a decreases up to s_pt) and σ(s) ≤ σ(s_{j+1}), so
    /// p·DRP(z) ≤ p·a(s_j)·exp(−D_j²/(2σ(s_{j+1})²)) with D_j = max(0, dist(c, seg j) − r).
    /// Every z has its nearest point on some segment, so the maximum over j bounds the disc.
    /// The exponentials are compared through their arguments and only the largest evaluated.
    pub fn upper_bound_segments(&self, c: Vec2, r: f32) -> f32 {
        let pts = self.frame.points();
        let s_at = self.frame.arc_lengths();
        if pts.len() < 2 || self.peak() <= 0.0 {
            return 0.0;
        }
        let mut best_ln = f32::NEG_INFINITY;
        for (w, ws) in pts.windows(2).zip(s_at.windows(2)) {
            let a = self.height(ws[0]);
            if a <= 0.0 {
                continue;
            }
            let dist = libm::sqrtf(seg_dist2(c, w[0], w[1]));
            let dmin = (dist - r).max(0.0);
            let sg = self.width(ws[1]);
            let ln = libm::logf(a) - dmin * dmin / (2.0 * sg * sg);
            if ln > best_ln {
                best_ln = ln;
            }
        }
        if best_ln == f32::NEG_INFINITY {
            0.0
        } else {
            self.probability * libm::expf(best_ln)
        }
    }

    /// ln of an upper bound of p_i·DRP_i over the axis-aligned square of half side `r`
    /// centred at `c` (and so over the disc of radius `r`, which it contains), without
    /// square roots or exponentials; −∞ where the mode has no field. Returns early with the
    /// whole-path bound once that is ≤ `ln_cut` (the caller's culling threshold).
    ///
    /// Proof: as [`ModeField::upper_bound_segments`], with the distance from a point z of the
    /// square to segment j bounded below by the distance between the square and the
    /// segment's box (the segment lies in its box). Per axis that gap is the gap between `c`
    /// and the box grown by `r`, so D_j² ≥ the squared distance from `c` to the grown box.
    /// The F search passes the half side of a grid cell or block here, not the radius of
    /// its circumscribed disc: the square is the cell itself, a third smaller in area than
    /// the disc's square, so the bound is tighter and still covers every point of the cell.
    /// The whole-path bound is the same with the path's box, a(0) and σ(s_pt).
    pub fn ln_upper_bound(&self, c: Vec2, r: f32, ln_cut: f32) -> f32 {
        self.ln_upper_bound_masked(c, r, ln_cut, self.frame.all_segments())
    }

    /// ln of the whole-path bound alone: a(0), σ(s_pt) and the distance to the path's box.
    pub fn ln_upper_bound_box(&self, c: Vec2, r: f32) -> f32 {
        self.ln_peak - self.frame.bbox().dist2_grown(c, r) * self.inv2s2_max
    }

    /// [`ModeField::ln_upper_bound`] over the segments in `mask` only: valid when `mask`
    /// holds every segment that can be nearest for a point of the square (see
    /// [`PathFrame::candidate_segments`], for the square's circumscribed disc), since only
    /// the nearest segment's term bounds a point.
    pub fn ln_upper_bound_masked(&self, c: Vec2, r: f32, ln_cut: f32, mask: u16) -> f32 {
        let whole = self.ln_upper_bound_box(c, r);
        if whole <= ln_cut {
            return whole;
        }
        let mut best = f32::NEG_INFINITY;
        let mut m = mask & self.frame.all_segments();
        while m != 0 {
            let j = (m.trailing_zeros() as usize) & (MAX_PATH_POINTS - 1);
            m &= m - 1;
            let ln = self.ln_a[j] - self.frame.box_gap2(j, c, r) * self.inv2s2[j];
            if ln > best {
                best = ln;
            }
        }
        best
    }

    /// The path's box grown until the field is below `floor` (in p·DRP units) outside it:
    /// peak·exp(−ρ²/(2σ_max²)) ≤ floor for ρ = σ_max·√(2·ln(peak/floor)).
    pub fn support(&self, floor: f32) -> crate::geometry::Aabb {
        let peak = self.peak();
        if peak <= floor {
            return crate::geometry::Aabb::EMPTY;
        }
        let sg = self.width(self.frame.length());
        let rho = sg * libm::sqrtf(2.0 * libm::logf(peak / floor.max(f32::MIN_POSITIVE)));
        self.frame.bbox().inflated(rho)
    }
}

/// Squared distance from `p` to the segment a–b.
pub(crate) fn seg_dist2(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let e = b - a;
    let w = p - a;
    let l2 = e.norm2();
    let t = if l2 > 0.0 {
        (w.dot(e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (w - e * t).norm2()
}

/// κ̄ of a polyline: the sum of the absolute turning angles at its interior points divided by
/// its length, i.e. the length-weighted mean of |κ| of the polyline read as a curve whose
/// curvature is concentrated at its vertices. The absolute value keeps an S-shaped lane
/// change from averaging to zero; the paper's "average curvature of points along the
/// trajectory" does not say which, and a lane change is exactly where uncertainty should
/// grow. Zero for straight and zero-length paths (`docs/deviations.md`, "κ̄").
pub fn mean_abs_curvature(frame: &PathFrame) -> f32 {
    let pts = frame.points();
    let len = frame.length();
    if pts.len() < 3 || len <= 0.0 {
        return 0.0;
    }
    let mut turn = 0.0;
    for w in pts.windows(3) {
        let e0 = w[1] - w[0];
        let e1 = w[2] - w[1];
        turn += libm::atan2f(e0.cross(e1), e0.dot(e1)).abs();
    }
    let k = turn / len;
    if k.is_finite() {
        k
    } else {
        0.0
    }
}

/// Validates one probability: finite and ≥ 0.
pub(crate) fn check_probability(p: f32, index: u8) -> Result<f32, InputError> {
    if !p.is_finite() {
        return Err(InputError::NonFinite {
            what: Quantity::ModeProbability,
            mode: Some(index),
            point: None,
        });
    }
    if p < 0.0 {
        return Err(InputError::OutOfRange {
            what: Quantity::ModeProbability,
            value: p,
        });
    }
    Ok(p)
}
