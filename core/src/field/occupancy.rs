//! The footprint occupancy term (not in the paper): a stopped car has zero-length predicted
//! paths, so a(s) = q(s − s_pt)² is zero everywhere and the car would be invisible. The
//! footprint rectangle carries a constant DRP with a Gaussian edge instead.

use crate::geometry::{Aabb, Vec2};

/// The rectangle an object covers: centre, unit heading, half length and half width.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Footprint {
    /// Centre, ego frame, m.
    pub centre: Vec2,
    /// Unit vector along the object's length.
    pub axis: Vec2,
    /// Half the length, m.
    pub half_length: f32,
    /// Half the width, m.
    pub half_width: f32,
}

impl Footprint {
    /// Squared distance from `p` to the rectangle (0 inside).
    pub fn dist2(&self, p: Vec2) -> f32 {
        let w = p - self.centre;
        let lx = (w.dot(self.axis).abs() - self.half_length).max(0.0);
        let ly = (self.axis.cross(w).abs() - self.half_width).max(0.0);
        lx * lx + ly * ly
    }

    /// The axis-aligned box of the rectangle.
    pub fn bbox(&self) -> Aabb {
        let ex = self.axis.x.abs() * self.half_length + self.axis.y.abs() * self.half_width;
        let ey = self.axis.y.abs() * self.half_length + self.axis.x.abs() * self.half_width;
        Aabb {
            min: Vec2::new(self.centre.x - ex, self.centre.y - ey),
            max: Vec2::new(self.centre.x + ex, self.centre.y + ey),
        }
    }
}
