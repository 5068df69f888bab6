//! The ego's Laplace-like field along its bicycle-model arc (paper §IV-B, eqs. 7–9):
//! DRP_ego = a_ego(s)·exp(−|d|/λ(s)), a_ego = q_ego·|s − v·t_la|, λ = (b_ego + k_ego|δ|)s + c_ego.

use super::mass::virtual_mass;
use super::RiskField;
use crate::ego::{EgoMotion, VehicleParams};
use crate::error::{in_range, InputError, Quantity};
use crate::geometry::{Aabb, Arc, Frenet, Vec2};
use crate::params::{EgoFieldParams, Params};

/// Below this speed δ is not derived from the yaw rate as atan(L·ω/v): the quotient blows up
/// as v → 0 while the path (v·t_la) shrinks to nothing, so the speed in the quotient is
/// held at 1 m/s. At 1 m/s the path is 6 m long, and yaw-rate noise of 0.01 rad/s gives a
/// curvature of 0.01 1/m, an offset of 0.18 m at its end.
const MIN_SPEED_FOR_YAW: f32 = 1.0;

/// Largest accepted speed, m/s (360 km/h).
const MAX_SPEED: f32 = 100.0;
/// Largest accepted |yaw rate|, rad/s (the ARS408 yaw signal spans ±327 °/s = 5.7 rad/s).
const MAX_YAW_RATE: f32 = 6.0;
/// Largest accepted |steering angle|, rad (about 69°, beyond any road-wheel lock).
const MAX_STEERING: f32 = 1.2;

/// The road-wheel angle δ of the bicycle model: the measured steering angle when there is
/// one, otherwise atan(L·ω/v) with v held at ≥ 1 m/s, and clamped so the curvature
/// tan δ / L stays within [`crate::geometry::MAX_CURVATURE`].
pub fn steering_from_motion(ego: &EgoMotion, wheelbase: f32) -> Result<f32, InputError> {
    let l = in_range(wheelbase, 0.5, 20.0, Quantity::Wheelbase)?;
    let delta = match ego.steering_angle {
        Some(d) => in_range(d, -MAX_STEERING, MAX_STEERING, Quantity::SteeringAngle)?,
        None => {
            let w = in_range(
                ego.yaw_rate,
                -MAX_YAW_RATE,
                MAX_YAW_RATE,
                Quantity::EgoYawRate,
            )?;
            let v = in_range(ego.speed, 0.0, MAX_SPEED, Quantity::EgoSpeed)?;
            libm::atanf(l * w / v.max(MIN_SPEED_FOR_YAW))
        }
    };
    let max = libm::atanf(l * crate::geometry::MAX_CURVATURE);
    Ok(delta.max(-max).min(max))
}

/// The ego field for one cycle (or one planning candidate).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoField {
    arc: Arc,
    /// v·t_la, m: where a_ego(s) reaches zero. Equal to the arc length unless the arc was
    /// capped at a half turn.
    reach: f32,
    steering: f32,
    mass: f32,
    q: f32,
    /// b_ego + k_ego·|δ|.
    slope: f32,
    c: f32,
}

impl EgoField {
    /// The field along `arc`, whose uncapped length `reach` is v·t_la, for road-wheel angle
    /// `steering` (enters λ) and virtual mass `mass`.
    pub fn new(
        arc: Arc,
        reach: f32,
        steering: f32,
        mass: f32,
        p: &EgoFieldParams,
    ) -> Result<EgoField, InputError> {
        let reach = in_range(
            reach,
            0.0,
            crate::geometry::MAX_LENGTH,
            Quantity::PathLength,
        )?;
        let steering = in_range(
            steering,
            -MAX_STEERING,
            MAX_STEERING,
            Quantity::SteeringAngle,
        )?;
        let mass = in_range(mass, 0.0, 1e9, Quantity::Mass)?;
        let q = in_range(p.q, 0.0, 1e3, Quantity::Parameter)?;
        let b = in_range(p.b, 0.0, 1e3, Quantity::Parameter)?;
        let k = in_range(p.k, 0.0, 1e3, Quantity::Parameter)?;
        // c > 0 keeps λ(s) ≥ c > 0: the exponent −|d|/λ never divides by zero.
        let c = in_range(p.c, 1e-3, 1e3, Quantity::Parameter)?;
        Ok(EgoField {
            arc,
            reach,
            steering,
            mass,
            q,
            slope: b + k * steering.abs(),
            c,
        })
    }

    /// The field of the measured ego motion: arc from the rear axle with curvature tan δ / L
    /// and length v·t_la; M from the vehicle's mass, its class's type factor and v.
    pub fn from_motion(
        ego: &EgoMotion,
        vehicle: &VehicleParams,
        params: &Params,
    ) -> Result<EgoField, InputError> {
        let v = in_range(ego.speed, 0.0, MAX_SPEED, Quantity::EgoSpeed)?;
        let delta = steering_from_motion(ego, vehicle.wheelbase)?;
        let t_la = in_range(params.ego.look_ahead, 0.0, 60.0, Quantity::Parameter)?;
        Self::candidate(
            libm::tanf(delta) / vehicle.wheelbase,
            v * t_la,
            v,
            vehicle,
            params,
        )
    }

    /// A planning candidate (paper §IV-C): an arc from the ego reference point with the given
    /// `curvature` and `length` (its own v·t_la, so a decelerating candidate is shorter),
    /// travelled at `speed` (for M). δ = atan(L·κ).
    pub fn candidate(
        curvature: f32,
        length: f32,
        speed: f32,
        vehicle: &VehicleParams,
        params: &Params,
    ) -> Result<EgoField, InputError> {
        let arc = Arc::from_ego(curvature, length)?;
        let speed = in_range(speed, 0.0, MAX_SPEED, Quantity::EgoSpeed)?;
        let l = in_range(vehicle.wheelbase, 0.5, 20.0, Quantity::Wheelbase)?;
        let m = in_range(vehicle.mass, 1.0, 1e6, Quantity::Mass)?;
        let t = params.classes.get(vehicle.class).type_factor;
        let mass = virtual_mass(m, t, speed, &params.mass);
        Self::new(arc, length, libm::atanf(l * curvature), mass, &params.ego)
    }

    /// The path.
    pub fn arc(&self) -> &Arc {
        &self.arc
    }
    /// The road-wheel angle δ, rad.
    pub fn steering(&self) -> f32 {
        self.steering
    }
    /// The virtual mass M.
    pub fn mass(&self) -> f32 {
        self.mass
    }
    /// v·t_la, m.
    pub fn reach(&self) -> f32 {
        self.reach
    }

    /// Height a_ego(s) = q_ego·|s − v·t_la|.
    pub fn height(&self, s: f32) -> f32 {
        self.q * (s - self.reach).abs()
    }
    /// Width λ(s) = (b_ego + k_ego·|δ|)·s + c_ego.
    pub fn width(&self, s: f32) -> f32 {
        self.slope * s + self.c
    }

    /// DRP_ego at Frenet coordinates of a point on or ahead of the start (s ≥ 0); zero beyond
    /// the path (s > length), where the paper's |s − v·t_la| would grow again.
    pub fn drp_frenet(&self, f: Frenet) -> f32 {
        if !(f.s >= 0.0 && f.s <= self.arc.length()) {
            return 0.0;
        }
        self.height(f.s) * libm::expf(-f.d.abs() / self.width(f.s))
    }

    /// DRP_ego at `p`.
    ///
    /// Behind the rear axle (s < 0) the projection is clamped to the start like an object's:
    /// the cross-section at s = 0 swept round the start point, a_ego(0)·exp(−|p − start|/c_ego).
    /// It is continuous at s = 0 and has died to 2 % two metres behind the axle, inside the
    /// ego's own rear overhang, so nothing leaks backwards (`docs/deviations.md`, "No backward
    /// leak"); an unclamped a_ego(s) would grow behind the ego.
    pub fn drp(&self, p: Vec2) -> f32 {
        let f = self.arc.project(p);
        if f.s < 0.0 && self.arc.length() > 0.0 {
            let r = (p - self.arc.origin()).norm();
            return self.height(0.0) * libm::expf(-r / self.c);
        }
        self.drp_frenet(f)
    }

    /// An upper bound of EDRF_ego over the disc of radius `r` around `c`.
    ///
    /// Proof: |d| is the distance to the circle (or line), which is 1-Lipschitz, so
    /// |d| ≥ |d(c)| − r on the disc. [`Arc::s_lipschitz_at`] confines s to
    /// [s(c) − lip·r, s(c) + lip·r] (or, if the disc reaches the centre or the cut, to the whole
    /// path). On that range clamped to [0, length], |s − reach| is convex, so its maximum is
    /// at an end of the range, and λ(s) is increasing, so exp(−|d|/λ) ≤ exp(−d_min/λ(s_hi)).
    /// The product of the two maxima bounds the product. Beyond the length the field is 0.
    /// Behind the start the cap a(0)·exp(−|p − start|/c) is covered too: the start lies on the
    /// circle, so |p − start| ≥ |d|, and c ≤ λ(s_hi).
    pub fn upper_bound(&self, c: Vec2, r: f32) -> f32 {
        let (fr, rho) = self.project_for_bound(c);
        self.upper_bound_at(fr, rho, r)
    }

    /// [`EgoField::upper_bound`] from the projection of the centre and its distance `rho` to
    /// the circle's centre.
    pub fn upper_bound_at(&self, fr: Frenet, rho: f32, r: f32) -> f32 {
        match self.bound_terms(fr, rho, r) {
            Some((a, dmin, lambda)) => self.mass * a * libm::expf(-dmin / lambda),
            None => 0.0,
        }
    }

    /// ln of [`EgoField::upper_bound`], −∞ where it is 0. Computed as
    /// ln(M·a) − d_min/λ, which spares the exponential that the F search's cached log-domain
    /// bounds would otherwise take and undo with a logarithm for every grid cell.
    pub fn ln_upper_bound(&self, c: Vec2, r: f32) -> f32 {
        let (fr, rho) = self.project_for_bound(c);
        match self.bound_terms(fr, rho, r) {
            Some((a, dmin, lambda)) if self.mass * a > 0.0 => {
                libm::logf(self.mass * a) - dmin / lambda
            }
            _ => f32::NEG_INFINITY,
        }
    }

    /// The projection of `c` and its distance from the circle's centre (∞ on a line), which
    /// both bounds start from.
    fn project_for_bound(&self, c: Vec2) -> (Frenet, f32) {
        let (fr, g) = self.arc.project_with_radius(c);
        let rho = match self.arc.radius() {
            Some(rad) => g * rad,
            None => f32::INFINITY,
        };
        (fr, rho)
    }

    /// The factors of the bound over the disc (see [`EgoField::upper_bound`]): the largest
    /// height a on the reachable s range, the least |d| and λ at the range's far end;
    /// `None` when the disc is beyond the path.
    fn bound_terms(&self, fr: Frenet, rho: f32, r: f32) -> Option<(f32, f32, f32)> {
        let len = self.arc.length();
        let (lip, crosses) = self.arc.s_lipschitz_at(fr, rho, r);
        let (lo, hi) = if crosses {
            (0.0, len)
        } else {
            (fr.s - lip * r, fr.s + lip * r)
        };
        if lo.is_nan() || lo > len || len <= 0.0 {
            return None;
        }
        let (lo, hi) = (lo.max(0.0), hi.min(len).max(0.0));
        let a = self.height(lo).max(self.height(hi));
        let dmin = (fr.d.abs() - r).max(0.0);
        Some((a, dmin, self.width(hi)))
    }

    /// The largest value the field takes anywhere: at s = 0 on the path.
    pub fn peak(&self) -> f32 {
        if self.arc.length() > 0.0 {
            self.mass * self.height(0.0).max(self.height(self.arc.length()))
        } else {
            0.0
        }
    }
}

impl RiskField for EgoField {
    fn value(&self, p: Vec2) -> f32 {
        self.mass * self.drp(p)
    }
    fn upper_bound(&self, c: Vec2, r: f32) -> f32 {
        EgoField::upper_bound(self, c, r)
    }
    /// The path's box grown by the distance at which even the widest cross-section,
    /// λ(length), has decayed the peak below `floor`: peak·exp(−ρ/λ) ≤ floor for
    /// ρ = λ·ln(peak/floor).
    fn support(&self, floor: f32) -> Aabb {
        let peak = self.peak();
        if peak <= floor || self.arc.length() <= 0.0 {
            return Aabb::EMPTY;
        }
        let rho = self.width(self.arc.length()) * libm::logf(peak / floor.max(f32::MIN_POSITIVE));
        let len = self.arc.length();
        // A circular arc stays within the box of its ends and its quarter-turn points; the
        // sampled points below are conservative because the half-turn cap keeps it to at
        // most four quarter-turn extremes, which eight samples plus the chord bound cover:
        // every point of the arc is within len/8·(len/8·|κ|/2) of the chord between two
        // samples, added to the margin.
        let mut b = Aabb::point(self.arc.origin());
        for i in 1..=8 {
            b = b.with(self.arc.point_at(len * (i as f32) / 8.0));
        }
        let seg = len / 8.0;
        let sag = seg * seg * self.arc.curvature().abs() * 0.125;
        b.inflated(rho + sag)
    }
}
