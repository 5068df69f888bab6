//! The object–object risk matrix for traffic-risk monitoring (paper §IV-A).

use crate::field::{ObjectField, RiskField};
use crate::geometry::{Aabb, Vec2};
use crate::grid::{
    block_centre, cell_centre, max_product, GridField, Peak, BLOCK_RADIUS, CELL_RADIUS,
};

/// The first object of a pair seen as a [`GridField`]: its cell bounds are its box bounds.
struct ObjectView<'a>(&'a ObjectField);

impl GridField for ObjectView<'_> {
    fn value(&self, p: Vec2) -> f32 {
        self.0.value(p)
    }
    fn ln_cell_bound(&mut self, ix: usize, iy: usize) -> f32 {
        self.0
            .ln_upper_bound(cell_centre(ix, iy), CELL_RADIUS, f32::NEG_INFINITY)
    }
    fn ln_block_bound(&mut self, bx: usize, by: usize) -> f32 {
        self.0
            .ln_upper_bound(block_centre(bx, by), BLOCK_RADIUS, f32::NEG_INFINITY)
    }
    fn peak(&self) -> f32 {
        self.0.peak()
    }
    fn support(&self, floor: f32) -> Aabb {
        self.0.support(floor)
    }
    fn foot(&self, p: Vec2) -> Option<Vec2> {
        // The nearest point of the most probable mode's path.
        let m = self
            .0
            .modes()
            .iter()
            .max_by(|x, y| x.probability().total_cmp(&y.probability()))?;
        let pts = m.frame().points();
        let s = m.frame().project(p).s;
        let sa = m.frame().arc_lengths();
        for (w, ws) in pts.windows(2).zip(sa.windows(2)) {
            if s <= ws[1] {
                let t = if ws[1] > ws[0] {
                    (s - ws[0]) / (ws[1] - ws[0])
                } else {
                    0.0
                };
                return Some(w[0] + (w[1] - w[0]) * t);
            }
        }
        pts.first().copied()
    }
    fn axis(&self, _p: Vec2) -> Vec2 {
        // Gaussian tubes have no cusp: any orthonormal pair serves.
        Vec2::new(1.0, 0.0)
    }
}

/// F_ij between two objects, at or below `floor` reported as 0.
///
/// The search is not symmetric in its two factors (seeds and bounds come from different
/// sides), so it runs both ways round and keeps the larger: F_ij = F_ji exactly, as eq. 11
/// says, and each run can only find a value the other missed.
pub fn object_pair_risk(a: &ObjectField, b: &ObjectField, floor: f32) -> Peak {
    let ab = max_product(&mut ObjectView(a), b, floor);
    let ba = max_product(&mut ObjectView(b), a, floor);
    if ba.value > ab.value {
        ba
    } else {
        ab
    }
}

/// The upper triangle of F_ij for up to `N` objects, F_ii = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct RiskMatrix<const N: usize> {
    f: [[f32; N]; N],
    n: usize,
}

impl<const N: usize> Default for RiskMatrix<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> RiskMatrix<N> {
    /// An empty matrix.
    pub const fn new() -> Self {
        RiskMatrix {
            f: [[0.0; N]; N],
            n: 0,
        }
    }

    /// Fills the matrix for `objects` (at most `N` are used; the rest are ignored and counted in
    /// the return value).
    pub fn compute(&mut self, objects: &[ObjectField], floor: f32) -> usize {
        let n = objects.len().min(N);
        self.n = n;
        for i in 0..n {
            self.f[i][i] = 0.0;
            for j in i + 1..n {
                let v = object_pair_risk(&objects[i], &objects[j], floor).value;
                self.f[i][j] = v;
                self.f[j][i] = v;
            }
        }
        objects.len() - self.n
    }

    /// Number of objects in the matrix.
    pub fn len(&self) -> usize {
        self.n
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// F_ij; 0 outside the filled part.
    pub fn get(&self, i: usize, j: usize) -> f32 {
        if i < self.n && j < self.n {
            self.f[i][j]
        } else {
            0.0
        }
    }
}
