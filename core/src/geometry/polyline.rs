//! Nearest-point (Frenet) projection onto a predicted path, with per-segment data computed
//! once per object and cycle so each projection costs a few multiply-adds per segment.

use super::{Aabb, Vec2};
use crate::capacity::MAX_PATH_POINTS;
use crate::error::{InputError, Quantity};

/// Consecutive points closer than this are merged: a zero-length segment has no direction,
/// and predictors emit them for stopped objects. 1 mm is far below any radar resolution.
const MERGE_DISTANCE: f32 = 1e-3;

/// A polyline prepared for projection: its points with coincident neighbours merged, the
/// reciprocal squared length of every segment and the arc length at every point.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PathFrame {
    points: [Vec2; MAX_PATH_POINTS],
    /// Arc length at each point; `s_at[n-1]` is the path length.
    s_at: [f32; MAX_PATH_POINTS],
    /// 1/|P_{j+1} − P_j|², never infinite because merged points are closer than 1 mm.
    inv_len2: [f32; MAX_PATH_POINTS],
    n: usize,
    bbox: Aabb,
}

/// Where a point projects onto a [`PathFrame`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PathProjection {
    /// Arc length of the nearest point, clamped to 0…length.
    pub s: f32,
    /// Squared distance to the nearest point, m².
    pub d2: f32,
    /// The nearest point is the start and the point lies behind the start's normal line:
    /// the path's field must not reach there (see `docs/deviations.md`, "No backward leak").
    pub behind: bool,
}

impl PathFrame {
    /// Prepares `points`. Rejects an empty path and non-finite points, naming the point;
    /// the `mode` index is only used in the error.
    pub fn new(points: &[Vec2], mode: u8) -> Result<PathFrame, InputError> {
        if points.is_empty() || points.len() > MAX_PATH_POINTS {
            return Err(InputError::OutOfRange {
                what: Quantity::PathPoint,
                value: points.len() as f32,
            });
        }
        let mut f = PathFrame {
            points: [Vec2::ZERO; MAX_PATH_POINTS],
            s_at: [0.0; MAX_PATH_POINTS],
            inv_len2: [0.0; MAX_PATH_POINTS],
            n: 0,
            bbox: Aabb::EMPTY,
        };
        for (i, &p) in points.iter().enumerate() {
            // Beyond 1e6 m the squared lengths below would overflow f32 precision badly.
            if !p.is_finite() || p.x.abs() > 1e6 || p.y.abs() > 1e6 {
                return Err(if p.is_finite() {
                    InputError::OutOfRange {
                        what: Quantity::PathPoint,
                        value: if p.x.abs() > p.y.abs() { p.x } else { p.y },
                    }
                } else {
                    InputError::NonFinite {
                        what: Quantity::PathPoint,
                        mode: Some(mode),
                        point: Some(i as u8),
                    }
                });
            }
            let n = f.len();
            if n >= MAX_PATH_POINTS {
                break;
            }
            if n > 0 {
                let prev = f.points[n - 1];
                let l2 = (p - prev).norm2();
                if l2 < MERGE_DISTANCE * MERGE_DISTANCE {
                    continue;
                }
                f.inv_len2[n - 1] = 1.0 / l2;
                f.s_at[n] = f.s_at[n - 1] + libm::sqrtf(l2);
            }
            f.points[n] = p;
            f.bbox = f.bbox.with(p);
            f.n = n + 1;
        }
        Ok(f)
    }

    /// Number of points after merging (≥ 1). The `min` is free and lets the compiler prove
    /// every index below it in bounds, so no panic path is left (tests/panic-never).
    pub fn len(&self) -> usize {
        self.n.min(MAX_PATH_POINTS)
    }
    /// Always false: a frame has at least its start point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The points after merging.
    pub fn points(&self) -> &[Vec2] {
        &self.points[..self.len()]
    }
    /// Arc length at each point.
    pub fn arc_lengths(&self) -> &[f32] {
        &self.s_at[..self.len()]
    }
    /// Arc lengths as the fixed array (entries past [`PathFrame::len`] are 0).
    pub(crate) fn arc_lengths_array(&self) -> &[f32; MAX_PATH_POINTS] {
        &self.s_at
    }
    /// Total length s_pt, m.
    pub fn length(&self) -> f32 {
        self.arc_lengths().last().copied().unwrap_or(0.0)
    }
    /// Bounding box of the points (and so of the whole polyline).
    pub fn bbox(&self) -> Aabb {
        self.bbox
    }

    /// Nearest-point projection, clamped at both ends. Ties go to the earlier segment, so the
    /// result is deterministic.
    pub fn project(&self, p: Vec2) -> PathProjection {
        self.project_masked(p, self.all_segments())
    }

    /// The segments that can hold the nearest point of some point of the disc of radius `r`
    /// around `c`, as a bit mask (bit j = segment j; `u16` holds all 15).
    ///
    /// Proof: for z in the disc, dist(z, seg j) ∈ [D_j − r, D_j + r] with D_j = dist(c, seg j).
    /// The nearest segment j* of z has dist(z, seg j*) ≤ min_k (D_k + r), so D_j* − r ≤
    /// min_k D_k + r: every segment failing that test is never nearest for any z of the disc.
    pub fn candidate_segments(&self, c: Vec2, r: f32) -> u16 {
        let mut d = [f32::INFINITY; MAX_PATH_POINTS];
        let mut min = f32::INFINITY;
        let nseg = self.len().saturating_sub(1);
        for (j, dj) in d.iter_mut().enumerate().take(nseg) {
            let (Some(&a), Some(&b), Some(&il)) = (
                self.points.get(j),
                self.points.get(j + 1),
                self.inv_len2.get(j),
            ) else {
                break;
            };
            let e = b - a;
            let w = c - a;
            let t = (w.dot(e) * il).clamp(0.0, 1.0);
            *dj = libm::sqrtf((w - e * t).norm2());
            min = min.min(*dj);
        }
        let lim = min + 2.0 * r;
        let mut mask = 0u16;
        for (j, &dj) in d.iter().enumerate().take(nseg) {
            if dj <= lim {
                mask |= 1 << j;
            }
        }
        mask
    }

    /// As [`PathFrame::project`], over the segments in `mask` only (from
    /// [`PathFrame::candidate_segments`]); identical to it for points of that disc. A path
    /// without segments, or an empty mask, projects onto the start point.
    pub fn project_masked(&self, p: Vec2, mask: u16) -> PathProjection {
        let w0 = p - self.points[0];
        let mut best = PathProjection {
            s: 0.0,
            d2: w0.norm2(),
            behind: false,
        };
        let mut first = true;
        let mut m = mask;
        while m != 0 {
            let j = m.trailing_zeros() as usize;
            m &= m - 1;
            let n = self.len();
            if j + 1 >= n {
                break;
            }
            let a = self.points[j];
            let e = self.points[j + 1] - a;
            let w = p - a;
            let t_raw = w.dot(e) * self.inv_len2[j];
            let t = t_raw.clamp(0.0, 1.0);
            let d2 = (w - e * t).norm2();
            if d2 < best.d2 || first {
                best = PathProjection {
                    s: self.s_at[j] + t * (self.s_at[j + 1] - self.s_at[j]),
                    d2,
                    behind: j == 0 && t_raw < 0.0,
                };
                first = false;
            }
        }
        best
    }

    /// All segments, as a mask for [`PathFrame::project_masked`].
    pub fn all_segments(&self) -> u16 {
        let nseg = self.len().saturating_sub(1) as u32;
        if nseg >= 16 {
            u16::MAX
        } else {
            ((1u32 << nseg) - 1) as u16
        }
    }
}
