//! Local refinement of a coarse maximum: a Hooke–Jeeves pattern search along the axes of the
//! first field's ridge and of the object's footprint. The Laplace cusp along the ego path (where the gradient jumps) lies
//! along a search axis instead of across it, and the pattern move follows ridges at any
//! other angle (an occupancy edge, a crossing object's tube) without zig-zagging step by step.

use super::clamp_to_extent;
use super::search::GridField;
use crate::field::{ObjectField, RiskField, SegmentMasks};
use crate::geometry::Vec2;

/// First step, m: half a cell, so the search starts inside the coarse cell's neighbourhood.
const FIRST_STEP: f32 = 0.5;
/// Last step, m: the argmax is located to about this (the accuracy target is 0.25 m).
const LAST_STEP: f32 = 0.01;
/// Evaluation budget per start, bounding the work for any input.
const MAX_EVALS: usize = 120;

struct Search<'a, A: GridField> {
    a: &'a A,
    b: &'a ObjectField,
    axes: [Vec2; 4],
    n_axes: usize,
    evals: usize,
    centre: Vec2,
    masks: SegmentMasks,
}

/// Radius around the start within which the object is evaluated on the start's candidate
/// segments only (exact there, see [`ObjectField::segment_masks`]); the search rarely
/// travels farther, and beyond it every segment is used.
const NEAR: f32 = 2.5;

impl<A: GridField> Search<'_, A> {
    fn f(&mut self, p: Vec2) -> f32 {
        self.evals += 1;
        let ob = if (p - self.centre).norm2() < NEAR * NEAR {
            self.b.value_masked(p, &self.masks)
        } else {
            self.b.value(p)
        };
        self.a.value(p) * ob
    }

    /// Hooke–Jeeves exploratory move: along each axis try +h, then −h, keep improvements.
    fn explore(&mut self, mut p: Vec2, mut v: f32, h: f32) -> (Vec2, f32) {
        let axes = self.axes;
        for &ax in axes.iter().take(self.n_axes) {
            let q = clamp_to_extent(p + ax * h);
            let w = self.f(q);
            if w > v {
                p = q;
                v = w;
                continue;
            }
            let q = clamp_to_extent(p - ax * h);
            let w = self.f(q);
            if w > v {
                p = q;
                v = w;
            }
        }
        (p, v)
    }
}

/// Improves (`v`, `p`) = (value, point); returns the best found.
pub fn refine<A: GridField>(a: &A, b: &ObjectField, p: Vec2, v: f32) -> (f32, Vec2) {
    let t = a.axis(p);
    // The second frame is the object's footprint: its occupancy edge is the other ridge a
    // maximum sits on when the object is near the ego path.
    let u = b.footprint().axis;
    let mut s = Search {
        a,
        b,
        axes: [t, Vec2::new(-t.y, t.x), u, Vec2::new(-u.y, u.x)],
        // Far from the footprint its edges are no ridge and the extra axes only cost.
        n_axes: if b.footprint().dist2(p) < 4.0 { 4 } else { 2 },
        evals: 0,
        centre: p,
        masks: b.segment_masks(p, NEAR),
    };
    let (mut base, mut bv) = (p, v);
    let mut h = FIRST_STEP;
    while h >= LAST_STEP && s.evals < MAX_EVALS {
        let (x, xv) = s.explore(base, bv, h);
        if xv > bv {
            // Pattern moves: keep jumping by the last displacement while it pays.
            let (mut prev, mut cur, mut cv) = (base, x, xv);
            while s.evals < MAX_EVALS {
                let y = clamp_to_extent(cur + (cur - prev));
                let yv = s.f(y);
                let (z, zv) = s.explore(y, yv, h);
                if zv > cv {
                    prev = cur;
                    cur = z;
                    cv = zv;
                } else {
                    break;
                }
            }
            base = cur;
            bv = cv;
        } else {
            h *= 0.5;
        }
    }
    (bv, base)
}
