//! The circular arc (straight line at zero curvature) of the kinematic bicycle model, with
//! its exact closed-form Frenet projection.

use super::trig::sinc;
use super::{Frenet, Vec2};
use crate::error::{finite, in_range, InputError, Quantity};

/// Curvatures below this are treated as a straight line in the arc-length formula only;
/// the offset formula needs no special case. At |κ| = 1e-7 1/m and 200 m the neglected
/// term of s = atan2(|κ|x, 1 − κy)/|κ| is below (κx)²/3 ≈ 1e-10 relative.
const STRAIGHT_CURVATURE: f32 = 1e-7;

/// Largest accepted |κ|, 1/m: a 1 m radius is beyond any road vehicle's steering lock.
pub const MAX_CURVATURE: f32 = 1.0;

/// Largest accepted path length, m (145 km/h over 6 s is 242 m; 1 km leaves room for the
/// planner's candidates and rejects garbage).
pub const MAX_LENGTH: f32 = 1000.0;

/// A path of constant curvature: start point, unit tangent at the start, signed curvature
/// (positive turning left) and length.
///
/// The length is capped at a half turn, π/|κ|: the Frenet projection onto a circle is
/// ambiguous beyond it (a point is "near" the path twice), and a vehicle turning more than
/// a U-turn within the look-ahead is manoeuvring at walking pace, where the field does not
/// apply anyway. See `docs/deviations.md`, "Ego path beyond a half turn".
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Arc {
    origin: Vec2,
    dir: Vec2,
    curvature: f32,
    length: f32,
}

impl Arc {
    /// An arc from `origin` with initial `heading` (rad from the ego x axis), `curvature`
    /// (1/m, |κ| ≤ [`MAX_CURVATURE`]) and `length` (m, 0 ≤ length ≤ [`MAX_LENGTH`]; capped at a
    /// half turn).
    pub fn new(origin: Vec2, heading: f32, curvature: f32, length: f32) -> Result<Arc, InputError> {
        if !origin.is_finite() {
            return Err(InputError::non_finite(Quantity::PathStart));
        }
        let heading = in_range(heading, -8.0, 8.0, Quantity::PathStart)?;
        let (c, s) = super::trig::sincos(heading);
        let dir = Vec2::new(c, s);
        Self::with_direction(origin, dir, curvature, length)
    }

    /// An arc from the ego reference point along the ego x axis.
    pub fn from_ego(curvature: f32, length: f32) -> Result<Arc, InputError> {
        Self::with_direction(Vec2::ZERO, Vec2::new(1.0, 0.0), curvature, length)
    }

    fn with_direction(
        origin: Vec2,
        dir: Vec2,
        curvature: f32,
        length: f32,
    ) -> Result<Arc, InputError> {
        let curvature = in_range(
            curvature,
            -MAX_CURVATURE,
            MAX_CURVATURE,
            Quantity::Curvature,
        )?;
        let length = in_range(
            finite(length, Quantity::PathLength)?,
            0.0,
            MAX_LENGTH,
            Quantity::PathLength,
        )?;
        let half_turn = if curvature.abs() > STRAIGHT_CURVATURE {
            core::f32::consts::PI / curvature.abs()
        } else {
            f32::INFINITY
        };
        Ok(Arc {
            origin,
            dir,
            curvature,
            length: length.min(half_turn),
        })
    }

    /// Start point.
    pub fn origin(&self) -> Vec2 {
        self.origin
    }
    /// Unit tangent at the start.
    pub fn direction(&self) -> Vec2 {
        self.dir
    }
    /// Signed curvature, 1/m.
    pub fn curvature(&self) -> f32 {
        self.curvature
    }
    /// Length after the half-turn cap, m.
    pub fn length(&self) -> f32 {
        self.length
    }

    /// `p` in the arc's start frame: x along the start tangent, y to its left.
    fn local(&self, p: Vec2) -> (f32, f32) {
        let w = p - self.origin;
        (w.dot(self.dir), self.dir.cross(w))
    }

    /// Exact Frenet coordinates of `p` relative to the full circle (or line) through the arc;
    /// `s` is in (−π/|κ|, π/|κ|] and is not clamped to the arc's length.
    ///
    /// With the centre at (0, 1/κ) in the start frame, d = 1/κ − sgn(κ)·|p − C|. Multiplying
    /// numerator and denominator by 1/κ + sgn(κ)|p − C| removes the cancellation of two huge
    /// terms at small κ:
    /// d = (2y − κ(x² + y²)) / (1 + √((κx)² + (1 − κy)²)),
    /// which is y at κ = 0 and never divides by less than 1. The arc length is the swept
    /// angle about the centre over |κ|: s = atan2(|κ|x, 1 − κy)/|κ|, and x at κ → 0.
    pub fn project(&self, p: Vec2) -> Frenet {
        self.project_with_radius(p).0
    }

    /// [`Arc::project`] and the point's distance from the circle's centre times |κ|
    /// (g = |κ|·ρ, 1 at the start point; meaningless for a straight line), which the bounds
    /// need and the projection computes anyway.
    pub fn project_with_radius(&self, p: Vec2) -> (Frenet, f32) {
        let (x, y) = self.local(p);
        let k = self.curvature;
        // On a straight line g is exactly √1 = 1; on a curve the root and the arctangent are
        // the cheaper ones of `geometry` (a root and an arctangent per ego field evaluation).
        let g = if k == 0.0 {
            1.0
        } else {
            super::root::sqrt((k * x) * (k * x) + (1.0 - k * y) * (1.0 - k * y))
        };
        let d = (2.0 * y - k * (x * x + y * y)) / (1.0 + g);
        let s = if k.abs() > STRAIGHT_CURVATURE {
            super::trig::atan2(k.abs() * x, 1.0 - k * y) / k.abs()
        } else {
            x
        };
        (Frenet { s, d }, g)
    }

    /// The point at arc length `s` (not clamped; extends the circle or line).
    pub fn point_at(&self, s: f32) -> Vec2 {
        let th = self.curvature * s;
        // x = sin θ / κ and y = (1 − cos θ)/κ written as s·sinc so κ = 0 needs no branch.
        let x = s * sinc(th);
        let y = s * super::trig::sin(0.5 * th) * sinc(0.5 * th);
        let n = Vec2::new(-self.dir.y, self.dir.x);
        self.origin + self.dir * x + n * y
    }

    /// The unit tangent at arc length `s`.
    pub fn tangent_at(&self, s: f32) -> Vec2 {
        let th = self.curvature * s;
        let (cs, sn) = super::trig::sincos(th);
        Vec2::new(
            cs * self.dir.x - sn * self.dir.y,
            sn * self.dir.x + cs * self.dir.y,
        )
    }

    /// Radius of the circle, `None` for a straight line. A lower bound of |p − C| is what
    /// bounds how fast `s` changes with `p` (see [`Arc::s_lipschitz`]).
    pub fn radius(&self) -> Option<f32> {
        if self.curvature.abs() > STRAIGHT_CURVATURE {
            Some(1.0 / self.curvature.abs())
        } else {
            None
        }
    }

    /// An upper bound of |∂s/∂p| over the disc of radius `r` around `p`, and whether that
    /// disc may cross the atan2 cut at the far side of the circle (where `s` jumps).
    ///
    /// On a circle of radius R, s = R·φ with φ the polar angle about the centre, so
    /// |∇s| = R/ρ at distance ρ from the centre. Over the disc ρ ≥ ρ₀ − r, hence the bound
    /// R/(ρ₀ − r); it is infinite when the disc reaches the centre. A straight line has
    /// |∇s| = 1 everywhere.
    pub fn s_lipschitz(&self, p: Vec2, r: f32) -> (f32, bool) {
        match self.radius() {
            None => (1.0, false),
            Some(rad) => {
                let (fr, g) = self.project_with_radius(p);
                self.s_lipschitz_at(fr, g * rad, r)
            }
        }
    }
}

impl Arc {
    /// [`Arc::s_lipschitz`] from an already computed projection `fr` and centre distance
    /// `rho`.
    ///
    /// The cut is the ray from the centre through the antipode of the start (s = ±πR). If
    /// the straight segment from `p` to a point of the disc crossed it, then just before the
    /// crossing |s| would still be within lip·r of |s(p)|; so when |s(p)| + lip·r < πR the
    /// segment cannot reach the cut and s changes by at most lip·r over the disc.
    pub fn s_lipschitz_at(&self, fr: Frenet, rho: f32, r: f32) -> (f32, bool) {
        match self.radius() {
            None => (1.0, false),
            Some(rad) => {
                if rho - r <= 1e-3 {
                    (f32::INFINITY, true)
                } else {
                    let lip = rad / (rho - r);
                    let crosses = core::f32::consts::PI * rad - fr.s.abs() <= lip * r;
                    (lip, crosses)
                }
            }
        }
    }
}
