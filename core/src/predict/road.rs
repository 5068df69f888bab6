//! The road the kinematic predictor assumes: a circular arc (or a line) through the ego
//! reference point, tangent to the ego x axis, with the curvature of the ego's predicted path.
//!
//! The radar sees no lane markings, so the only estimate of the road's shape is the ego's own
//! motion: a driver follows the road, so the ego path's curvature is the road's. Lanes are
//! parallel to this arc, the ego lane centred on it.

use crate::geometry::Vec2;
use crate::predict::trig;

/// Below this |κ| (a 10 000 km radius) the road is treated as a straight line: over 1 km its
/// arc deviates from the line by κ·s²/2 = 5 cm, under the path tolerance, and the arc formulas'
/// division by κ would only add rounding noise.
pub(crate) const STRAIGHT_CURVATURE: f32 = 1e-7;

/// A point in the road's Frenet frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RoadPoint {
    /// Arc length along the road's reference line (the ego path) to the foot point, m.
    pub s: f32,
    /// Signed lateral offset from the reference line, m, positive left.
    pub d: f32,
    /// Unit tangent of the road at the foot point, in the ego frame.
    pub tangent: Vec2,
}

impl RoadPoint {
    /// The unit normal (the tangent turned left).
    pub fn normal(&self) -> Vec2 {
        Vec2::new(-self.tangent.y, self.tangent.x)
    }
}

/// The assumed road: its reference line has constant curvature.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Road {
    curvature: f32,
}

impl Road {
    /// A road of curvature `curvature` (1/m, positive turning left). A non-finite value gives
    /// a straight road.
    pub fn new(curvature: f32) -> Self {
        let curvature = if curvature.is_finite() {
            curvature
        } else {
            0.0
        };
        Self { curvature }
    }

    /// The curvature of the reference line, 1/m.
    pub fn curvature(&self) -> f32 {
        self.curvature
    }

    /// The exact Frenet coordinates of `p`, in closed form.
    ///
    /// With u = κx, w = 1 − κy, q = √(u² + w²): the foot point's angle is atan2(u, w), so
    /// s = atan2(u, w)/κ, and d = (1 − q)/κ, rewritten as (2y − κ(x² + y²))/(1 + q) so it stays
    /// exact as κ → 0. The tangent is (w, u)/q. A point at the centre of curvature has no
    /// foot point; it gets the tangent at s = 0.
    pub fn frenet(&self, p: Vec2) -> RoadPoint {
        let k = self.curvature;
        if libm::fabsf(k) < STRAIGHT_CURVATURE {
            return RoadPoint {
                s: p.x,
                d: p.y,
                tangent: Vec2::new(1.0, 0.0),
            };
        }
        let u = k * p.x;
        let w = 1.0 - k * p.y;
        let q = libm::sqrtf(u * u + w * w);
        let d = (2.0 * p.y - k * p.norm2()) / (1.0 + q);
        let s = libm::atan2f(u, w) / k;
        let tangent = if q > 1e-6 {
            Vec2::new(w / q, u / q)
        } else {
            Vec2::new(1.0, 0.0)
        };
        RoadPoint { s, d, tangent }
    }

    /// The lane index of lateral offset `d`: 0 is the ego lane, positive to the left.
    /// Saturates at ±100 lanes (far beyond any sensor range) instead of overflowing.
    pub fn lane_of(d: f32, lane_width: f32) -> i8 {
        libm::roundf(d / lane_width).clamp(-100.0, 100.0) as i8
    }
}

/// Walks a curve parallel to the road (at a lateral offset that may change per point) in equal
/// steps of reference arc length, with one (cos, sin) pair per walk instead of one per point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walker {
    /// Current point on the reference line.
    p: Vec2,
    /// Unit tangent there.
    t: Vec2,
    /// Chord of the reference line for one step.
    chord: Vec2,
    /// (cos, sin) of the road's turn over one step.
    rot: (f32, f32),
    /// The step turns at all; on a straight road the rotations are skipped.
    turning: bool,
}

impl Walker {
    /// A walker at the reference-line point `p` with unit tangent `t`, stepping `ds` (signed)
    /// along a reference line of curvature `k`.
    pub(crate) fn new(p: Vec2, t: Vec2, ds: f32, k: f32) -> Self {
        let mut w = Self {
            p,
            t,
            chord: Vec2::ZERO,
            rot: (1.0, 0.0),
            turning: false,
        };
        w.set_step(ds, k);
        w
    }

    /// Changes the step length, keeping the position.
    pub(crate) fn set_step(&mut self, ds: f32, k: f32) {
        let half = 0.5 * k * ds;
        let (c, s) = trig::sincos(half);
        // The chord of an arc of angle 2h and length ds is ds·sinc(h), turned by h.
        self.chord = trig::rotate(self.t, (c, s)) * (ds * trig::sinc(half));
        self.rot = (c * c - s * s, 2.0 * s * c);
        self.turning = half != 0.0;
    }

    /// One step forward.
    pub(crate) fn step(&mut self) {
        self.p = self.p + self.chord;
        if self.turning {
            self.t = trig::rotate(self.t, self.rot);
            self.chord = trig::rotate(self.chord, self.rot);
        }
    }

    /// The point at lateral offset `d` from the current reference point.
    pub(crate) fn at(&self, d: f32) -> Vec2 {
        Vec2::new(self.p.x - d * self.t.y, self.p.y + d * self.t.x)
    }
}

/// Segments needed so a polyline through equally spaced samples of a curve of length `length`
/// that turns by `angle` in total deviates from it by at most `tol`: one segment of angle φ on
/// radius r has sagitta r·φ²/8, so n ≥ √(length·angle/(8·tol)). At least 1, at most `max`.
pub(crate) fn arc_segments(length: f32, angle: f32, tol: f32, max: usize) -> usize {
    trig::ceil_count(libm::sqrtf(libm::fabsf(length * angle) / (8.0 * tol)), max)
}
