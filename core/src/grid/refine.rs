//! Local refinement of a coarse maximum: a Hooke–Jeeves pattern search along the axes of the
//! first field's ridge and of the object's footprint. The Laplace cusp along the ego path (where the gradient jumps) lies
//! along a search axis instead of across it, and the pattern move follows ridges at any
//! other angle (an occupancy edge, a crossing object's tube) without zig-zagging step by step.
//! It ends with a polish: a snap onto the ridge (the cusp, which no step size resolves to
//! 1 % cheaply) and one parabolic step per ridge axis, which let the last step be 2 cm.

use super::clamp_to_extent;
use super::search::GridField;
use crate::field::{ObjectField, SegmentMasks};
use crate::geometry::Vec2;

/// First step, m: a quarter cell. The start is the best sample of its cell, so the maximum
/// is usually within a fraction of a cell, and pattern moves double the stride while they
/// pay, so a farther one is still reached. In the accuracy test (tests/f_accuracy.rs) 0.5,
/// 0.25 and 0.125 gave the same worst error; 0.25 saves 9 % of the refinement's evaluations
/// against 0.5 and keeps a step in hand.
const FIRST_STEP: f32 = 0.25;
/// Last step, m: the argmax is located to about this (the accuracy target is 0.25 m).
const LAST_STEP: f32 = 0.02;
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

/// Radius of the disc whose candidate segments the object is evaluated on (exact inside
/// it, see [`ObjectField::segment_masks`]). When the search leaves the disc the masks are
/// made again around the new point. A smaller disc keeps fewer segments per mode, and the
/// search moves about a metre from its start at most, so 1 m re-centres rarely (at 2.5 m
/// without re-centring, the masks held three times the segments).
const NEAR: f32 = 1.0;

impl<A: GridField> Search<'_, A> {
    fn f(&mut self, p: Vec2) -> f32 {
        self.evals += 1;
        if (p - self.centre).norm2() >= NEAR * NEAR {
            self.centre = p;
            self.masks = self.b.segment_masks(p, NEAR);
        }
        self.a.value(p) * self.b.value_masked(p, &self.masks)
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

/// `u` is at least 15° away from both `t` and its normal (|sin|, |cos| > sin 15°).
fn skew(t: Vec2, u: Vec2) -> bool {
    const SIN_15: f32 = 0.2588;
    t.cross(u).abs() > SIN_15 && t.dot(u).abs() > SIN_15
}

/// Improves (`v`, `p`) = (value, point) with at most `budget` evaluations (and never more
/// than [`MAX_EVALS`] plus the polish); returns the best found and the evaluations spent.
pub fn refine<A: GridField>(
    a: &A,
    b: &ObjectField,
    p: Vec2,
    v: f32,
    budget: u32,
) -> (f32, Vec2, u32) {
    let cap = MAX_EVALS.min(budget as usize);
    let t = a.axis(p);
    // The second frame is the object's footprint: its occupancy edge is the other ridge a
    // maximum sits on when the object is near the ego path.
    let u = b.footprint().axis;
    let mut s = Search {
        a,
        b,
        axes: [t, Vec2::new(-t.y, t.x), u, Vec2::new(-u.y, u.x)],
        // Far from the footprint its edges are no ridge and the extra axes only cost. Nor
        // do they help when the footprint is within 15° of the ridge's axes: there they are
        // the same directions again, and a pair of nearly parallel axes makes every
        // exploratory move net a tiny step, so the pattern search creeps (one lead car
        // 4° off the ego path took 130 evaluations where 40 do).
        n_axes: if b.footprint().dist2(p) < 4.0 && skew(t, u) {
            4
        } else {
            2
        },
        evals: 0,
        centre: p,
        masks: b.segment_masks(p, NEAR),
    };
    let (mut base, mut bv) = (p, v);
    let mut h = FIRST_STEP;
    while h >= LAST_STEP && s.evals < cap {
        let (x, xv) = s.explore(base, bv, h);
        if xv > bv {
            // Pattern moves: keep jumping by the last displacement while it pays.
            let (mut prev, mut cur, mut cv) = (base, x, xv);
            while s.evals < cap {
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
    // The polish takes at most 7 evaluations.
    let (v, p) = if s.evals + 7 <= budget as usize {
        polish(&mut s, base, bv, 2.0 * h)
    } else {
        (bv, base)
    };
    (v, p, s.evals as u32)
}

/// Final polish after the pattern search: snap onto the first field's ridge (the Laplace
/// cusp, where no step size is fine enough) and one parabolic step per axis.
fn polish<A: GridField>(s: &mut Search<'_, A>, mut p: Vec2, mut v: f32, h: f32) -> (f32, Vec2) {
    if let Some(f) = s.a.foot(p) {
        if (f - p).norm2() < 4.0 * h * h {
            let f = clamp_to_extent(f);
            let w = s.f(f);
            if w > v {
                p = f;
                v = w;
            }
        }
    }
    let axes = s.axes;
    for &ax in axes.iter().take(2) {
        let (qm, qp) = (clamp_to_extent(p - ax * h), clamp_to_extent(p + ax * h));
        let (fm, fp) = (s.f(qm), s.f(qp));
        let curv = fm + fp - 2.0 * v;
        if curv < 0.0 {
            let t = (0.5 * (fm - fp) / curv).clamp(-1.0, 1.0);
            let q = clamp_to_extent(p + ax * (t * h));
            let w = s.f(q);
            if w > v {
                p = q;
                v = w;
            }
        }
        if fm > v {
            p = qm;
            v = fm;
        }
        if fp > v {
            p = qp;
            v = fp;
        }
    }
    (v, p)
}
