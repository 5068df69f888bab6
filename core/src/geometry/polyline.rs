//! Nearest-point (Frenet) projection onto a predicted path, with per-segment data computed
//! once per object and cycle so each projection costs a few multiply-adds per segment.

use super::select::{clamp, min};
use super::{Aabb, Vec2};
use crate::capacity::MAX_PATH_POINTS;
use crate::error::{InputError, Quantity};

/// Consecutive points closer than this are merged: a zero-length segment has no direction,
/// and predictors emit them for stopped objects. 1 mm is far below any radar resolution.
const MERGE_DISTANCE: f32 = 1e-3;

// Segment indices are taken modulo MAX_PATH_POINTS (a mask the compiler can see is in
// bounds, so the hot loops carry no bounds checks and no panic path), and segment sets are
// u16 masks.
const _: () = assert!(MAX_PATH_POINTS.is_power_of_two() && MAX_PATH_POINTS <= 16);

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
    /// P_{j+1} − P_j per segment.
    edge: [Vec2; MAX_PATH_POINTS],
    /// s_{j+1} − s_j per segment.
    seg_len: [f32; MAX_PATH_POINTS],
    /// Centre and half extents of each segment's axis-aligned box, for the F search's
    /// per-segment bounds ([`PathFrame::box_gap2`]).
    seg_mid: [Vec2; MAX_PATH_POINTS],
    seg_half: [Vec2; MAX_PATH_POINTS],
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
            edge: [Vec2::ZERO; MAX_PATH_POINTS],
            seg_len: [0.0; MAX_PATH_POINTS],
            seg_mid: [Vec2::ZERO; MAX_PATH_POINTS],
            seg_half: [Vec2::ZERO; MAX_PATH_POINTS],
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
                f.edge[n - 1] = p - prev;
                f.seg_len[n - 1] = f.s_at[n] - f.s_at[n - 1];
                f.seg_mid[n - 1] = (prev + p) * 0.5;
                f.seg_half[n - 1] = Vec2::new((p.x - prev.x).abs(), (p.y - prev.y).abs()) * 0.5;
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
    /// Squared distance from `c` to the box of segment `j` grown by `r` on every side: a
    /// lower bound of (dist(c, segment j) − r)² when that is positive. `j` is taken modulo
    /// [`MAX_PATH_POINTS`]; past the last segment the box is the origin point.
    ///
    /// Per axis the gap is u = |c − mid| − half − r and its positive part is (u + |u|)/2,
    /// exact in floats, which on the Cortex-M7's FPv4 (no VMAXNM) is two instructions
    /// where a compare-and-select is four; this runs once per segment per bound.
    #[inline(always)]
    pub fn box_gap2(&self, j: usize, c: Vec2, r: f32) -> f32 {
        let j = j & (MAX_PATH_POINTS - 1);
        let (mid, half) = (self.seg_mid[j], self.seg_half[j]);
        let ux = (c.x - mid.x).abs() - half.x - r;
        let uy = (c.y - mid.y).abs() - half.y - r;
        let (gx, gy) = (ux + ux.abs(), uy + uy.abs());
        0.25 * (gx * gx + gy * gy)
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
    ///
    /// The test runs on squared distances, D_j² ≤ (min_k D_k + 2r)², so it takes one square
    /// root per call instead of one per segment (a software `sqrtf` is ~50 instructions on
    /// the Cortex-M7). The limit is widened by 1e-5 relative so float rounding of the square
    /// and the root (within 2.4e-7) can only add a segment, never drop one.
    pub fn candidate_segments(&self, c: Vec2, r: f32) -> u16 {
        let mut d2 = [f32::INFINITY; MAX_PATH_POINTS];
        let mut min2 = f32::INFINITY;
        let nseg = self.len().saturating_sub(1);
        for (j, dj) in d2.iter_mut().enumerate().take(nseg) {
            let (Some(&a), Some(&e), Some(&il)) =
                (self.points.get(j), self.edge.get(j), self.inv_len2.get(j))
            else {
                break;
            };
            let w = c - a;
            let t = clamp(w.dot(e) * il, 0.0, 1.0);
            *dj = (w - e * t).norm2();
            min2 = min(min2, *dj);
        }
        let lim = super::root::sqrt(min2) + 2.0 * r;
        let lim2 = lim * lim * (1.0 + 1e-5);
        let mut mask = 0u16;
        for (j, &dj) in d2.iter().enumerate().take(nseg) {
            if dj <= lim2 {
                mask |= 1 << j;
            }
        }
        mask
    }

    /// As [`PathFrame::project`], over the segments in `mask` only (from
    /// [`PathFrame::candidate_segments`]); identical to it for points of that disc. A path
    /// without segments, or an empty mask, projects onto the start point.
    ///
    /// The scan keeps only the squared distance and the segment of the nearest so far (the
    /// first of equally near ones) and works out the arc length once at the end: carrying
    /// four values through every comparison cost 16 instructions per segment on the M7.
    pub fn project_masked(&self, p: Vec2, mask: u16) -> PathProjection {
        let mut m = mask & self.all_segments();
        if m == 0 {
            return PathProjection {
                s: 0.0,
                d2: (p - self.points[0]).norm2(),
                behind: false,
            };
        }
        let (mut bj, mut bd2) = (0usize, f32::INFINITY);
        while m != 0 {
            let j = (m.trailing_zeros() as usize) & (MAX_PATH_POINTS - 1);
            m &= m - 1;
            let (_, d2) = self.segment_projection(p, j);
            if d2 < bd2 {
                bd2 = d2;
                bj = j;
            }
        }
        let j = bj & (MAX_PATH_POINTS - 1);
        let (t_raw, d2) = self.segment_projection(p, j);
        PathProjection {
            s: self.s_at[j] + clamp(t_raw, 0.0, 1.0) * self.seg_len[j],
            d2,
            behind: j == 0 && t_raw < 0.0,
        }
    }

    /// Projection of `p` onto segment `j` (mod [`MAX_PATH_POINTS`]): the unclamped segment
    /// parameter and the squared distance.
    #[inline(always)]
    fn segment_projection(&self, p: Vec2, j: usize) -> (f32, f32) {
        let j = j & (MAX_PATH_POINTS - 1);
        let (a, e) = (self.points[j], self.edge[j]);
        let w = p - a;
        let t_raw = w.dot(e) * self.inv_len2[j];
        let t = clamp(t_raw, 0.0, 1.0);
        (t_raw, (w - e * t).norm2())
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
