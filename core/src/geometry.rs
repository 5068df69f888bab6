//! Plane geometry in the ego frame: x forward, y to the left, metres, origin at the ego
//! reference point (the rear-axle centre, which is where the bicycle-model arc starts).

use core::ops::{Add, Mul, Neg, Sub};

/// A point or vector in the plane, metres (or m/s, m/s² for velocities and accelerations).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Vec2 {
    /// Longitudinal component, forward positive.
    pub x: f32,
    /// Lateral component, left positive.
    pub y: f32,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from components.
    pub const fn new(x: f32, y: f32) -> Self {
        Self { x, y }
    }
    /// Dot product.
    pub fn dot(self, o: Vec2) -> f32 {
        self.x * o.x + self.y * o.y
    }
    /// z-component of the 3-D cross product (positive when `o` is to the left of `self`).
    pub fn cross(self, o: Vec2) -> f32 {
        self.x * o.y - self.y * o.x
    }
    /// Squared length.
    pub fn norm2(self) -> f32 {
        self.dot(self)
    }
    /// Length.
    pub fn norm(self) -> f32 {
        libm::sqrtf(self.norm2())
    }
    /// Both components finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
    /// Rotated counter-clockwise by `angle` radians.
    pub fn rotated(self, angle: f32) -> Vec2 {
        let (c, s) = trig::sincos(angle);
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f32> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f32) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

mod aabb;
mod arc;
mod polyline;
pub(crate) mod root;
pub(crate) mod select;
pub(crate) mod trig;

pub use aabb::Aabb;
pub use arc::{Arc, MAX_CURVATURE, MAX_LENGTH};
pub use polyline::{PathFrame, PathProjection};

/// Frenet coordinates of a point relative to a path: arc length `s` from the path's start
/// along the path, and signed lateral offset `d` (left positive), m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Frenet {
    /// Arc length of the nearest point on the path, m. Negative behind the start.
    pub s: f32,
    /// Signed lateral offset, m, positive to the left of the direction of travel.
    pub d: f32,
}
