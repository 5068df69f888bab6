//! The curves of the kinematic modes, sampled into as few polyline points as keep them within
//! the path tolerance.
//!
//! Every builder starts the path with the object's position (exactly) and appends at most
//! `max` further points; callers pass `max ≤ MAX_PATH_POINTS − 1`, so a push never fails.

use crate::geometry::Vec2;
use crate::mode::Path;
use crate::predict::road::{arc_segments, Road, Walker};
use crate::predict::state::RoadState;
use crate::predict::trig;

/// Appends `p`. The builders never exceed the capacity (see the module doc); the check only
/// guards that invariant in debug builds.
fn push(out: &mut Path, p: Vec2) {
    let pushed = out.push(p);
    debug_assert!(pushed.is_ok(), "path capacity invariant broken");
}

/// A walker at the object's foot point on the reference line.
fn walker_at(st: &RoadState, ds: f32, k: f32, position: Vec2) -> Walker {
    let n = st.at.normal();
    let foot = position - n * st.at.d;
    Walker::new(foot, st.at.tangent, ds, k)
}

/// Follows the object's lane (constant offset from the reference line) for `travel` metres
/// (signed: negative runs against the road direction).
pub(crate) fn along_lane(
    road: &Road,
    st: &RoadState,
    position: Vec2,
    travel: f32,
    tol: f32,
    max: usize,
    out: &mut Path,
) {
    out.clear();
    push(out, position);
    let k = road.curvature();
    let span = travel / st.lane_scale;
    let n = arc_segments(travel, k * span, tol, max);
    let mut w = walker_at(st, span / n as f32, k, position);
    for _ in 0..n {
        w.step();
        push(out, w.at(st.at.d));
    }
}

/// Stopping distance from speed `v` at deceleration `decel`, capped at the distance covered
/// within `horizon`: v²/(2a) if the object stops in time, v·T − a·T²/2 otherwise.
pub(crate) fn braking_distance(v: f32, decel: f32, horizon: f32) -> f32 {
    let v = libm::fabsf(v);
    if v <= decel * horizon {
        v * v / (2.0 * decel)
    } else {
        v * horizon - 0.5 * decel * horizon * horizon
    }
}

/// The shape of a sinusoidal lane change, possibly already under way.
///
/// The whole manoeuvre is d(τ) = d_b − A·(1 + cos(π·τ/T))/2 for τ in 0…T, from d_b − A to the
/// target-lane centre d_b, with peak lateral speed π·|A|/(2T). An object already moving
/// towards the target at u is placed at the phase φ₀ where the profile's lateral speed equals
/// u, sin φ₀ = u/v_peak (on the accelerating half), and A is chosen so the profile passes
/// through its current offset: A = 2·(d_b − d₀)/(1 + cos φ₀). It has T·(1 − φ₀/π) to go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LaneChangeShape {
    /// Target-lane centre d_b, m.
    pub(crate) target_d: f32,
    /// Signed amplitude A of the whole manoeuvre, m.
    pub(crate) amplitude: f32,
    /// Duration T of the whole manoeuvre, s.
    pub(crate) period: f32,
    /// (cos φ₀, sin φ₀).
    pub(crate) phase0: (f32, f32),
    /// Time left, T·(1 − φ₀/π), s.
    pub(crate) remaining: f32,
}

/// A lane change of `shape` at the constant speed along the road, then the target lane to the
/// horizon.
///
/// A polyline through n equal steps of the profile deviates from it by at most
/// (T₁/T)²·|A|·π²/(16·n²) (the profile's largest second derivative times h²/8, T₁ the part of
/// the manoeuvre inside the horizon), which sets the steps of the change itself; the rest is a
/// lane-following arc.
#[allow(clippy::too_many_arguments)]
pub(crate) fn lane_change(
    road: &Road,
    st: &RoadState,
    position: Vec2,
    shape: &LaneChangeShape,
    horizon: f32,
    tol: f32,
    max: usize,
    out: &mut Path,
) {
    out.clear();
    push(out, position);
    let k = road.curvature();
    let v = st.v_along;
    let t1 = shape.remaining.min(horizon);
    let t2 = horizon - t1;
    let frac = t1 / shape.period;
    // A tail needs a segment of its own once the change ends measurably before the horizon.
    let tail = t2 > 1e-3 && max >= 2;
    let budget = if tail { max - 1 } else { max };

    let amplitude = shape.amplitude;
    let profile_need =
        frac * core::f32::consts::PI * libm::sqrtf(libm::fabsf(amplitude) / (16.0 * tol));
    let span1 = v * t1 / st.lane_scale;
    let n_arc = arc_segments(v * t1, k * span1, tol, budget);
    let n_profile = trig::ceil_count(profile_need, budget);
    let n1 = n_arc.max(n_profile);

    let mut w = walker_at(st, span1 / n1 as f32, k, position);
    let phase_rot = trig::sincos(core::f32::consts::PI * frac / n1 as f32);
    let mut phase = Vec2::new(shape.phase0.0, shape.phase0.1);
    let mut d = st.at.d;
    for _ in 0..n1 {
        w.step();
        phase = trig::rotate(phase, phase_rot);
        d = shape.target_d - amplitude * 0.5 * (1.0 + phase.x);
        push(out, w.at(d));
    }
    if tail {
        // The recurrence ends at cos π = −1 up to rounding; snap to the target lane exactly.
        if t1 >= shape.remaining {
            d = shape.target_d;
        }
        let span2 = v * t2 / st.lane_scale;
        let n2 = arc_segments(v * t2, k * span2, tol, max - n1);
        w.set_step(span2 / n2 as f32, k);
        for _ in 0..n2 {
            w.step();
            push(out, w.at(d));
        }
    }
}

/// Constant acceleration and constant turn rate in the ground plane (CTRA), from `position`
/// along unit direction `dir` at speed `v0` ≥ 0, acceleration `a` along the path and turn rate
/// `omega`. A decelerating object stops (it never reverses); the path then ends there.
///
/// The steps are equal in time. Over one step the chord is the distance covered times
/// sinc(ω·Δt/2), turned by ω·Δt/2 from the heading: exact at constant speed, and off by a
/// term of order a·ω·Δt³ otherwise.
#[allow(clippy::too_many_arguments)]
pub(crate) fn ctra(
    position: Vec2,
    dir: Vec2,
    v0: f32,
    a: f32,
    omega: f32,
    horizon: f32,
    tol: f32,
    max: usize,
    out: &mut Path,
) {
    out.clear();
    push(out, position);
    let t = if a < 0.0 && v0 + a * horizon < 0.0 {
        v0 / -a
    } else {
        horizon
    };
    let v_end = (v0 + a * t).max(0.0);
    let n = arc_segments(v0.max(v_end) * t, omega * t, tol, max);
    let dt = t / n as f32;
    let half = 0.5 * omega * dt;
    let (hc, hs) = trig::sincos(half);
    let rot = (hc * hc - hs * hs, 2.0 * hs * hc);
    let chord_scale = trig::sinc(half);
    let mut chord_dir = trig::rotate(dir, (hc, hs));
    let mut p = position;
    let mut v = v0;
    for _ in 0..n {
        let v_next = (v + a * dt).max(0.0);
        p = p + chord_dir * (0.5 * (v + v_next) * dt * chord_scale);
        chord_dir = trig::rotate(chord_dir, rot);
        v = v_next;
        push(out, p);
    }
}
