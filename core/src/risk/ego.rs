//! F between the ego and each object, with the ego field's cell bounds shared by every object
//! of the cycle.

use crate::field::{EgoField, ObjectField, RiskField};
use crate::geometry::{Aabb, Vec2};
use crate::grid::{max_product_within, EgoGrid, GridField, Peak, SearchStats};

/// The ego field of one cycle with its cached grid bounds. Build it once per cycle (or
/// [`EgoRisk::reset`] it), then call [`EgoRisk::risk`] per object.
#[derive(Clone, Debug)]
pub struct EgoRisk {
    field: EgoField,
    grid: EgoGrid,
    floor: f32,
    stats: SearchStats,
}

impl EgoRisk {
    /// For `field`, reporting interaction risks at or below `floor` as 0 (normally
    /// [`crate::Params::negligible_ir`]).
    pub fn new(field: EgoField, floor: f32) -> Self {
        EgoRisk {
            field,
            grid: EgoGrid::new(),
            floor,
            stats: SearchStats::default(),
        }
    }

    /// Replaces the ego field (next cycle) without reallocating the grid.
    pub fn reset(&mut self, field: EgoField, floor: f32) {
        self.field = field;
        self.floor = floor;
        self.grid.clear();
    }

    /// The ego field.
    pub fn field(&self) -> &EgoField {
        &self.field
    }

    /// What the last [`EgoRisk::risk`] call spent (for profiling and the cost-floor
    /// comparison).
    pub fn last_stats(&self) -> SearchStats {
        self.stats
    }

    /// Cells whose ego bound was computed this cycle (for profiling).
    pub fn cells_computed(&self) -> u32 {
        self.grid.computed()
    }

    /// F_ego,object = max over the grid of EDRF_ego·EDRF_object, and where. Kept out of line so
    /// profilers can attribute its cost.
    #[inline(never)]
    pub fn risk(&mut self, object: &ObjectField) -> Peak {
        let mut unlimited = u32::MAX;
        self.risk_within(object, &mut unlimited)
    }

    /// [`EgoRisk::risk`] within a work `budget` (see [`crate::grid::max_product_within`]),
    /// which it decrements; [`EgoRisk::last_stats`] tells whether the search completed.
    #[inline(never)]
    pub fn risk_within(&mut self, object: &ObjectField, budget: &mut u32) -> Peak {
        let floor = self.floor;
        let mut view = EgoView {
            field: &self.field,
            grid: &mut self.grid,
        };
        max_product_within(&mut view, object, floor, &mut self.stats, budget)
    }

    /// IR_ego,object at `p` (paper eq. 10).
    pub fn interaction(&self, object: &ObjectField, p: Vec2) -> f32 {
        self.field.value(p) * object.value(p)
    }
}

struct EgoView<'a> {
    field: &'a EgoField,
    grid: &'a mut EgoGrid,
}

impl GridField for EgoView<'_> {
    fn value(&self, p: Vec2) -> f32 {
        self.field.value(p)
    }
    fn ln_cell_bound(&mut self, ix: usize, iy: usize) -> f32 {
        self.grid.ln_cell(self.field, ix, iy)
    }
    fn ln_block_bound(&mut self, bx: usize, by: usize) -> f32 {
        self.grid.ln_block(self.field, bx, by)
    }
    fn peak(&self) -> f32 {
        self.field.peak()
    }
    fn support(&self, floor: f32) -> Aabb {
        self.field.support(floor)
    }
    fn foot(&self, p: Vec2) -> Option<Vec2> {
        let arc = self.field.arc();
        let s = arc.project(p).s.min(arc.length()).max(0.0);
        Some(arc.point_at(s))
    }
    fn sample_point(&self, c: Vec2, half: f32) -> Vec2 {
        let arc = self.field.arc();
        let f = arc.project(c);
        if f.d.abs() > 1.5 * half || f.s < 0.0 || f.s > arc.length() {
            return c;
        }
        let t = arc.tangent_at(f.s);
        let foot = c - Vec2::new(-t.y, t.x) * f.d;
        // max/min, not clamp: clamp asserts lo ≤ hi and would leave a panic path.
        Vec2::new(
            foot.x.max(c.x - half).min(c.x + half),
            foot.y.max(c.y - half).min(c.y + half),
        )
    }
    fn axis(&self, p: Vec2) -> Vec2 {
        let arc = self.field.arc();
        let s = arc.project(p).s.min(arc.length()).max(0.0);
        arc.tangent_at(s)
    }
}
