//! F = max over the grid of A(x, y)·B(x, y), by bound-pruned coarse search plus local
//! refinement.
//!
//! 1. The region: the grid extent ∩ A's support at floor/peak(B) ∩ B's support at
//!    floor/peak(A). Outside it one factor is below floor/peak(other), so the product is below
//!    `floor`.
//! 2. Seeds: the object's footprint centre and corners and, per mode, the path point where A's bound times
//!    the mode's height is largest, with its foot point on A's path and the midpoint between
//!    (the product of a Laplace ridge and a Gaussian ridge peaks between the two ridges).
//! 3. Every cell of the region whose bound UB_A(cell)·UB_B(cell) exceeds max(best, floor) is
//!    evaluated at its centre (or where A's ridge crosses it); the others provably hold
//!    nothing above the best value found. B's bounds are taken over the cell square itself,
//!    A's over its circumscribed disc.
//! 4. The best few cells and seeds, and the cell with the highest surviving bound, are refined
//!    by a pattern search and a polish (see [`super::refine`]).

use super::refine::refine;
use super::{
    block_centre, cell_centre, cell_range, clamp_to_extent, BLOCK, BLOCK_HALF, BLOCK_RADIUS,
    CELL_HALF, EXTENT, NBX, NBY,
};
use crate::capacity::MAX_MODES;
use crate::field::ObjectField;
use crate::geometry::{Aabb, Vec2};

/// The maximum of a product and where it is reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Peak {
    /// The value, ≥ 0. Zero when the search proved the maximum is below the floor.
    pub value: f32,
    /// Where it is reached, ego frame, m.
    pub at: Vec2,
}

/// The first factor of a product: a field with cheap per-cell bounds.
pub trait GridField {
    /// The field's value.
    fn value(&self, p: Vec2) -> f32;
    /// ln of an upper bound over cell (`ix`, `iy`) (may be cached); −∞ for none.
    fn ln_cell_bound(&mut self, ix: usize, iy: usize) -> f32;
    /// ln of an upper bound over block (`bx`, `by`) of [`super::BLOCK`]² cells.
    fn ln_block_bound(&mut self, bx: usize, by: usize) -> f32;
    /// The largest value anywhere.
    fn peak(&self) -> f32;
    /// A box outside which the field is below `floor`.
    fn support(&self, floor: f32) -> Aabb;
    /// The nearest point of the field's ridge (its path) to `p`, if it has one.
    fn foot(&self, p: Vec2) -> Option<Vec2>;
    /// The direction along the field's ridge near `p` (unit), for the refinement axes.
    fn axis(&self, p: Vec2) -> Vec2;
    /// Where to sample the cell centred at `c` with half side `half`: the point of the cell
    /// nearest the field's ridge when the ridge crosses the cell, else `c`. A Laplace cusp
    /// falls by exp(−0.5/λ) between a ridge on a cell edge and the centre, enough to rank the
    /// right cell below a worse one; sampling on the ridge removes that aliasing.
    fn sample_point(&self, c: Vec2, half: f32) -> Vec2 {
        let _ = half;
        c
    }
}

fn ln_of(v: f32) -> f32 {
    if v > 0.0 {
        libm::logf(v)
    } else {
        f32::NEG_INFINITY
    }
}

/// Passes of the approximate best-first block order, and the ln-bound step between them.
const ORDER_PASSES: usize = 8;
const ORDER_STEP: f32 = 1.0;

/// Fraction of the best coarse value a second start needs to be refined.
const RUNNER_UP: f32 = 0.8;

/// Most refinement starts per search.
const STARTS: usize = 2;

/// Seeds closer than this to an evaluated seed are skipped, m.
const SEED_SEP: f32 = 0.25;

/// Most seeds per search: the centre, four corners and three per mode.
const MAX_SEEDS: usize = 5 + 3 * MAX_MODES;

/// The seed points evaluated so far.
struct Seeds {
    pts: [Vec2; MAX_SEEDS],
    n: usize,
}

impl Seeds {
    fn new() -> Self {
        Seeds {
            pts: [Vec2::ZERO; MAX_SEEDS],
            n: 0,
        }
    }
    /// Records `p` and returns true unless it is within [`SEED_SEP`] of a recorded point
    /// (or the list is full, which the seed count above rules out).
    fn insert(&mut self, p: Vec2) -> bool {
        let n = self.n.min(MAX_SEEDS);
        if self.pts[..n]
            .iter()
            .any(|&q| (q - p).norm2() < SEED_SEP * SEED_SEP)
        {
            return false;
        }
        match self.pts.get_mut(n) {
            Some(slot) => {
                *slot = p;
                self.n = n + 1;
                true
            }
            None => false,
        }
    }
}

/// A small fixed list of the best points seen, best first.
struct Best {
    pts: [(f32, Vec2); STARTS],
    n: usize,
}

impl Best {
    fn new() -> Self {
        Best {
            pts: [(0.0, Vec2::ZERO); STARTS],
            n: 0,
        }
    }
    fn top(&self) -> f32 {
        if self.n > 0 {
            self.pts[0].0
        } else {
            0.0
        }
    }
    /// Inserts unless a better point lies within `sep` (same basin, already represented).
    fn offer(&mut self, v: f32, p: Vec2, sep: f32) {
        let sep2 = sep * sep;
        let n = self.n.min(STARTS);
        for i in 0..n {
            if (self.pts[i].1 - p).norm2() < sep2 {
                if v > self.pts[i].0 {
                    self.pts[i] = (v, p);
                    self.sort();
                }
                return;
            }
        }
        if self.n < STARTS {
            self.pts[self.n] = (v, p);
            self.n += 1;
        } else if v > self.pts[STARTS - 1].0 {
            self.pts[STARTS - 1] = (v, p);
        } else {
            return;
        }
        self.sort();
    }
    fn sort(&mut self) {
        // Insertion sort of at most three entries, descending.
        for i in 1..self.n.min(STARTS) {
            let mut j = i;
            while j > 0 && self.pts[j].0 > self.pts[j - 1].0 {
                self.pts.swap(j, j - 1);
                j -= 1;
            }
        }
    }
}

/// What one F search spent: the evaluations of the product and the object bounds it took.
/// `docs/performance.md` compares these with the cost floor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SearchStats {
    /// Evaluations at seed points.
    pub seed_evals: u32,
    /// Object bounds over 4 × 4 m blocks, each with its segment masks.
    pub block_bounds: u32,
    /// Object bounds over cells.
    pub cell_bounds: u32,
    /// Evaluations at cell sample points.
    pub cell_evals: u32,
    /// Evaluations in the refinement.
    pub refine_evals: u32,
    /// Refinement starts.
    pub starts: u32,
    /// Work units spent (see [`max_product_within`]).
    pub units: u32,
    /// The coarse pass finished: F is the grid maximum to the refinement's accuracy. False
    /// when the work budget ran out first; F is then the best value found, a lower bound.
    pub complete: bool,
}

impl SearchStats {
    /// All evaluations of the product.
    pub fn evaluations(&self) -> u32 {
        self.seed_evals + self.cell_evals + self.refine_evals
    }
}

/// F = max over the grid extent of `a`·`b`, with its argmax. Values at or below `floor` are
/// reported as 0 (at `b`'s footprint centre).
pub fn max_product<A: GridField>(a: &mut A, b: &ObjectField, floor: f32) -> Peak {
    max_product_counted(a, b, floor, &mut SearchStats::default())
}

/// [`max_product`], recording what the search spent in `stats` (overwritten).
pub fn max_product_counted<A: GridField>(
    a: &mut A,
    b: &ObjectField,
    floor: f32,
    stats: &mut SearchStats,
) -> Peak {
    let mut unlimited = u32::MAX;
    max_product_within(a, b, floor, stats, &mut unlimited)
}

/// Block bounds per evaluation's worth of work: the bound and the block's segment masks
/// cost about two and a half evaluations on the Cortex-M7 (docs/timing.md).
const BLOCK_WEIGHT: u32 = 2;

/// [`max_product_counted`] within a work `budget`, which it decrements. The unit is one
/// mode's share of an evaluation: an evaluation, a cell bound or a seed of an object with n
/// modes costs n + 1 units (the modes and the ego/occupancy term), a block bound with its
/// masks twice that, because their cost grows with the modes (about 450 Cortex-M7
/// instructions per unit, `docs/timing.md`). When the budget runs out the coarse pass stops where it is and the
/// refinement gets what is left, at least nothing: `stats.complete` is false and F is the
/// best value found, a lower bound of the grid maximum. The budget is what makes the cost
/// of a step bounded for any input; the blocks are visited best bound first, so a search cut
/// short has looked where the maximum most likely is. Seeds are always evaluated (at most
/// 23), and a refinement step in progress finishes (at most 17 evaluations past its cap),
/// so a search may spend up to 40 evaluations' worth more than it was given; the budget
/// then reads 0.
pub fn max_product_within<A: GridField>(
    a: &mut A,
    b: &ObjectField,
    floor: f32,
    stats: &mut SearchStats,
    budget: &mut u32,
) -> Peak {
    *stats = SearchStats::default();
    let start_budget = *budget;
    let peak = search(a, b, floor, stats, budget);
    stats.units = start_budget.saturating_sub(*budget);
    peak
}

/// Takes `units` from `budget` if it holds them; false (and nothing taken) if not.
fn spend(budget: &mut u32, units: u32) -> bool {
    match budget.checked_sub(units) {
        Some(left) => {
            *budget = left;
            true
        }
        None => false,
    }
}

fn search<A: GridField>(
    a: &mut A,
    b: &ObjectField,
    floor: f32,
    stats: &mut SearchStats,
    budget: &mut u32,
) -> Peak {
    stats.complete = true;
    // Units per evaluation of this object (see max_product_within).
    // `max(1)`: never 0, which the panic-never check needs to see for the divisions below.
    let w = (b.modes().len() as u32).saturating_add(1).max(1);
    let floor = if floor.is_finite() && floor > 0.0 {
        floor
    } else {
        f32::MIN_POSITIVE
    };
    let centre = b.footprint().centre;
    let none = Peak {
        value: 0.0,
        at: clamp_to_extent(centre),
    };
    let (pa, pb) = (a.peak(), b.peak());
    let prod = pa * pb;
    if prod.is_nan() || prod <= floor {
        return none;
    }
    let region = EXTENT
        .intersection(a.support(floor / pb))
        .intersection(crate::field::RiskField::support(b, floor / pa));
    if region.is_empty() {
        return none;
    }
    let ir = |a: &A, p: Vec2| a.value(p) * crate::field::RiskField::value(b, p);

    let mut best = Best::new();
    // Seeds. Modes of one object share their start and often their top point, so a seed
    // within SEED_SEP of one already taken is skipped unevaluated: it would land in the same
    // basin, and a seed only sets where the culling threshold starts (never what is culled).
    let mut seen = Seeds::new();
    let mut seed = |a: &mut A, p: Vec2, best: &mut Best| {
        let p = clamp_to_extent(p);
        if seen.insert(p) {
            best.offer(ir(a, p), p, 1.0);
        }
    };
    seed(a, centre, &mut best);
    // The occupancy plateau times a sloped field peaks on the footprint's rim, usually at
    // the corner nearest the other field's ridge, which a 1 m cell centre can miss by 0.7 m.
    let fp = b.footprint();
    let (ax, n) = (fp.axis, Vec2::new(-fp.axis.y, fp.axis.x));
    for (sl, sw) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        seed(
            a,
            centre + ax * (sl * fp.half_length) + n * (sw * fp.half_width),
            &mut best,
        );
    }
    for m in b.modes() {
        let pts = m.frame().points();
        let mut top = (f32::NEG_INFINITY, None);
        for (j, &p) in pts.iter().enumerate() {
            let ((x0, x1), (y0, y1)) = cell_range(Aabb::point(p));
            if x1 <= x0 || y1 <= y0 {
                continue;
            }
            let w = a.ln_cell_bound(x0, y0) + m.ln_weighted_height(j);
            if w > top.0 {
                top = (w, Some(p));
            }
        }
        if let Some(p) = top.1 {
            seed(a, p, &mut best);
            if let Some(f) = a.foot(p) {
                seed(a, f, &mut best);
                seed(a, (p + f) * 0.5, &mut best);
            }
        }
    }

    stats.seed_evals = seen.n as u32;
    *budget = budget.saturating_sub(stats.seed_evals * w);
    // Bound-pruned coarse pass, block by block, then cell by cell, in the log domain so no
    // bound needs an exponential.
    let ((x0, x1), (y0, y1)) = cell_range(region);
    let ln_pb = libm::logf(pb);
    let ln_floor = libm::logf(floor);
    let mut loose = (f32::NEG_INFINITY, Vec2::ZERO);
    // Two passes over blocks: every block's bound is computed against the seeds' threshold,
    // then the surviving blocks are visited and each is skipped when its bound is ≤ the best
    // value found so far. The test per block is the same bound as before, only against a
    // threshold that has risen, so the culling stays a proof (a block is skipped only when its
    // bound is ≤ a value already found). The second pass takes the blocks in approximate
    // best-bound order (below), so a search the work budget cuts short has looked where the
    // maximum most likely is. Each entry keeps its block's segment masks (12 bytes), which
    // cost about 4,400 Cortex-M7 instructions to make again.
    let mut queue = [(f32::NEG_INFINITY, 0.0f32, 0u8, 0u8, [0u16; MAX_MODES]); NBX * NBY];
    let mut nq = 0usize;
    let thr0 = ln_of(best.top()).max(ln_floor);
    'blocks: for by in y0 / BLOCK..y1.div_ceil(BLOCK) {
        for bx in x0 / BLOCK..x1.div_ceil(BLOCK) {
            let la = a.ln_block_bound(bx, by);
            if la + ln_pb <= thr0 {
                continue;
            }
            let bc = block_centre(bx, by);
            if la + b.ln_upper_bound_box(bc, BLOCK_HALF) <= thr0 {
                continue;
            }
            if !spend(budget, BLOCK_WEIGHT * w) {
                stats.complete = false;
                break 'blocks;
            }
            stats.block_bounds += 1;
            let masks = b.segment_masks(bc, BLOCK_RADIUS);
            let lb = b.ln_upper_bound_masked(bc, BLOCK_HALF, thr0 - la, &masks);
            if la + lb <= thr0 {
                continue;
            }
            if let Some(slot) = queue.get_mut(nq) {
                *slot = (la + lb, lb, bx as u8, by as u8, masks);
                nq += 1;
            }
        }
    }
    // Best bound first, approximately: passes over the queue take the blocks within
    // ORDER_STEP·k of the highest bound, k = 1, 2, …, then the rest; a visited entry's bound
    // is set to −∞. A sort would be exact but leaves panic paths (see above), and a few
    // scans of at most 280 entries are cheap beside one block's cells.
    let top_ub = queue
        .iter()
        .take(nq)
        .fold(f32::NEG_INFINITY, |m, e| m.max(e.0));
    'passes: for pass in 1..=ORDER_PASSES + 1 {
        let cut = if pass > ORDER_PASSES {
            f32::NEG_INFINITY
        } else {
            top_ub - ORDER_STEP * pass as f32
        };
        for entry in queue.iter_mut().take(nq) {
            let (ub_block, lb, bx, by, masks) = *entry;
            if ub_block == f32::NEG_INFINITY || (ub_block < cut && pass <= ORDER_PASSES) {
                continue;
            }
            entry.0 = f32::NEG_INFINITY;
            let (bx, by) = (bx as usize, by as usize);
            if ub_block <= ln_of(best.top()).max(ln_floor) {
                continue;
            }
            for iy in (by * BLOCK).max(y0)..((by + 1) * BLOCK).min(y1) {
                for ix in (bx * BLOCK).max(x0)..((bx + 1) * BLOCK).min(x1) {
                    let thr = ln_of(best.top()).max(ln_floor);
                    let la = a.ln_cell_bound(ix, iy);
                    if la + lb <= thr {
                        continue;
                    }
                    let c = cell_centre(ix, iy);
                    if !spend(budget, w) {
                        stats.complete = false;
                        break 'passes;
                    }
                    stats.cell_bounds += 1;
                    let ub = la + b.ln_upper_bound_masked(c, CELL_HALF, thr - la, &masks);
                    if ub <= thr {
                        continue;
                    }
                    if !spend(budget, w) {
                        stats.complete = false;
                        break 'passes;
                    }
                    let c = a.sample_point(c, 0.5 * super::CELL);
                    stats.cell_evals += 1;
                    let v = a.value(c) * b.value_masked(c, &masks);
                    best.offer(v, c, 1.5);
                    if ub > loose.0 && v < best.top() {
                        loose = (ub, c);
                    }
                }
            }
        }
    }
    if loose.0 > ln_of(best.top()) && spend(budget, w) {
        let v = ir(a, loose.1);
        best.offer(v, loose.1, 1.5);
    }

    // Refinement.
    let mut out = none;
    let top = best.top();
    for &(v, p) in best.pts.iter().take(best.n) {
        // A runner-up basin below 0.8 of the best coarse value was never seen to overtake it
        // in the accuracy test (tests/f_accuracy.rs, same worst error at 0.5 and 0.8);
        // refining it costs as much as the whole coarse pass of a typical object.
        if v < RUNNER_UP * top {
            continue;
        }
        let (v, p, evals) = refine(a, b, p, v, *budget / w);
        *budget = budget.saturating_sub(evals * w);
        stats.starts += 1;
        stats.refine_evals += evals;
        if v > out.value {
            out = Peak { value: v, at: p };
        }
    }
    if out.value <= floor {
        none
    } else {
        out
    }
}
