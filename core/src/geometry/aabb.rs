//! Axis-aligned boxes, the cheapest lower bound on the distance to a path.

use super::select::{max, pos};
use super::Vec2;

/// An axis-aligned box in the ego frame. Empty when `min > max` in either axis.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Aabb {
    /// Lower-left corner.
    pub min: Vec2,
    /// Upper-right corner.
    pub max: Vec2,
}

impl Aabb {
    /// The empty box: every union with it is the other box.
    pub const EMPTY: Aabb = Aabb {
        min: Vec2::new(f32::INFINITY, f32::INFINITY),
        max: Vec2::new(f32::NEG_INFINITY, f32::NEG_INFINITY),
    };

    /// The box of one point.
    pub const fn point(p: Vec2) -> Aabb {
        Aabb { min: p, max: p }
    }

    /// True when the box contains no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    /// The smallest box holding `self` and `p`.
    pub fn with(self, p: Vec2) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x.min(p.x), self.min.y.min(p.y)),
            max: Vec2::new(self.max.x.max(p.x), self.max.y.max(p.y)),
        }
    }

    /// The smallest box holding both.
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x.min(o.min.x), self.min.y.min(o.min.y)),
            max: Vec2::new(self.max.x.max(o.max.x), self.max.y.max(o.max.y)),
        }
    }

    /// The overlap of both (possibly empty).
    pub fn intersection(self, o: Aabb) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x.max(o.min.x), self.min.y.max(o.min.y)),
            max: Vec2::new(self.max.x.min(o.max.x), self.max.y.min(o.max.y)),
        }
    }

    /// Grown by `r` on every side.
    pub fn inflated(self, r: f32) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x - r, self.min.y - r),
            max: Vec2::new(self.max.x + r, self.max.y + r),
        }
    }

    /// Squared Euclidean distance from `p` to the box (0 inside). A lower bound of the
    /// squared distance from `p` to anything inside the box.
    pub fn dist2(&self, p: Vec2) -> f32 {
        self.dist2_grown(p, 0.0)
    }

    /// `self.inflated(r).dist2(p)` without building the grown box: the F search's bounds
    /// take it per segment and cell.
    pub fn dist2_grown(&self, p: Vec2, r: f32) -> f32 {
        let dx = pos(max(self.min.x - p.x, p.x - self.max.x) - r);
        let dy = pos(max(self.min.y - p.y, p.y - self.max.y) - r);
        dx * dx + dy * dy
    }
}
