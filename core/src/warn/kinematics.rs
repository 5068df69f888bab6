//! Longitudinal kinematics along the ego's corridor: acceleration-aware TTC and the
//! deceleration the ego needs after a reaction time.
//!
//! Both treat a braking object as coming to rest and then staying there (a braking car does
//! not reverse), which a plain constant-relative-acceleration formula gets wrong once the
//! object has stopped.

/// Reported when a collision cannot be avoided by braking at all (it happens during the
/// reaction time, or the gap is already gone), m/s². Larger than any tyre can deliver, so
/// it exceeds every threshold, and finite, so it stays printable and comparable.
pub const UNAVOIDABLE_DECEL: f32 = 20.0;

/// Objects whose speed along the corridor is below this, m/s, are oncoming. Between it and
/// zero the object is treated as stationary: the radar's 0.25 m/s speed quantisation makes a
/// parked car read slightly negative.
const ONCOMING_SPEED: f32 = -1.0;

/// The longitudinal state of the ego and one object along the corridor.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Longitudinal {
    /// Gap from the ego's front bumper to the object's near face, m.
    pub range: f32,
    /// Ego speed, m/s.
    pub v_ego: f32,
    /// Ego acceleration, m/s².
    pub a_ego: f32,
    /// Object ground speed along the corridor, m/s (negative when oncoming).
    pub v_obj: f32,
    /// Object ground acceleration along the corridor, m/s².
    pub a_obj: f32,
}

/// Position and speed of a body that keeps a constant acceleration until it stops (only a
/// body moving forward and braking stops; anything else keeps its acceleration).
#[derive(Clone, Copy)]
struct Motion {
    x0: f32,
    v: f32,
    a: f32,
}

impl Motion {
    fn stop_time(&self) -> Option<f32> {
        (self.v > 0.0 && self.a < 0.0).then(|| self.v / -self.a)
    }
    fn at(&self, t: f32) -> (f32, f32) {
        let t = match self.stop_time() {
            Some(ts) if t > ts => ts,
            _ => t,
        };
        (
            self.x0 + self.v * t + 0.5 * self.a * t * t,
            self.v + self.a * t,
        )
    }
    /// Polynomial coefficients of the position on an interval, depending on whether the
    /// body has stopped by `t_mid`.
    fn coefficients(&self, t_mid: f32) -> (f32, f32, f32) {
        match self.stop_time() {
            Some(ts) if t_mid > ts => (self.at(ts).0, 0.0, 0.0),
            _ => (self.x0, self.v, 0.5 * self.a),
        }
    }
}

/// First `t` in `[ta, tb]` with `c0 + c1·t + c2·t² ≤ 0`, if any.
fn first_non_positive(c0: f32, c1: f32, c2: f32, ta: f32, tb: f32) -> Option<f32> {
    let g = |t: f32| c0 + c1 * t + c2 * t * t;
    if g(ta) <= 0.0 {
        return Some(ta);
    }
    let mut best: Option<f32> = None;
    let mut consider = |t: f32| {
        if t.is_finite() && t > ta && t <= tb && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    if libm::fabsf(c2) < 1e-9 {
        if c1 < 0.0 {
            consider(-c0 / c1);
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc >= 0.0 {
            let sq = libm::sqrtf(disc);
            consider((-c1 - sq) / (2.0 * c2));
            consider((-c1 + sq) / (2.0 * c2));
        }
    }
    best
}

impl Longitudinal {
    fn ego(&self) -> Motion {
        Motion {
            x0: 0.0,
            v: self.v_ego,
            a: self.a_ego,
        }
    }
    fn obj(&self) -> Motion {
        let v = self.object_speed();
        Motion {
            x0: self.range,
            v,
            a: self.a_obj,
        }
    }
    /// Object speed with the stationary band applied.
    fn object_speed(&self) -> f32 {
        if self.v_obj < 0.0 && self.v_obj >= ONCOMING_SPEED {
            0.0
        } else {
            self.v_obj
        }
    }

    /// Closing speed, m/s, positive when the gap shrinks.
    pub fn closing_speed(&self) -> f32 {
        self.v_ego - self.object_speed()
    }

    /// The first time the gap closes when both keep their accelerations (each stopping, not
    /// reversing, when braking), s; `None` when it never closes.
    pub fn ttc(&self) -> Option<f32> {
        first_contact(self.ego(), self.obj())
    }

    /// The state `t` seconds later, both keeping their accelerations (stopping when braking).
    pub fn advanced(&self, t: f32) -> Longitudinal {
        let (xe, ve) = self.ego().at(t);
        let (xo, vo) = self.obj().at(t);
        Longitudinal {
            range: xo - xe,
            v_ego: ve,
            a_ego: if ve <= 0.0 && self.a_ego < 0.0 {
                0.0
            } else {
                self.a_ego
            },
            v_obj: vo,
            a_obj: if vo <= 0.0 && self.a_obj < 0.0 && self.object_speed() > 0.0 {
                0.0
            } else {
                self.a_obj
            },
        }
    }

    /// Constant deceleration (positive) the ego needs, starting `reaction` seconds from now,
    /// to never close the gap to zero. During the reaction the ego keeps its current
    /// deceleration, but not an acceleration (the Euro NCAP robot releases the throttle
    /// first). The object keeps its acceleration and stops if it brakes.
    ///
    /// An oncoming object cannot be avoided by braking; its value is the relative
    /// deceleration that would cancel the closing speed, which makes it warn earlier than a
    /// same-direction object at the same range.
    pub fn required_decel(&self, reaction: f32) -> f32 {
        if !(self.range.is_finite() && self.v_ego.is_finite() && self.v_obj.is_finite()) {
            return 0.0;
        }
        let during = Longitudinal {
            a_ego: self.a_ego.min(0.0),
            ..*self
        };
        if let Some(t) = during.ttc() {
            if t <= reaction {
                return UNAVOIDABLE_DECEL;
            }
        }
        let s = during.advanced(reaction.max(0.0));
        let (g, ve, vo) = (s.range, s.v_ego.max(0.0), s.v_obj);
        if ve <= 0.0 {
            return 0.0;
        }
        if g <= 0.01 {
            return UNAVOIDABLE_DECEL;
        }
        let a_obj = if vo <= 0.0 { 0.0 } else { s.a_obj };
        let a = if vo < ONCOMING_SPEED {
            let u = ve - vo;
            u * u / (2.0 * g)
        } else if vo <= 0.0 {
            ve * ve / (2.0 * g)
        } else if a_obj < 0.0 {
            let d_stop = vo * vo / (2.0 * -a_obj);
            let a_stop = ve * ve / (2.0 * (g + d_stop));
            let u = ve - vo;
            if u > 0.0 {
                // The speeds match after 2g/u under the matching deceleration; if the object is
                // still moving then, matching is the binding case, otherwise the gap at rest is.
                let a_match = u * u / (2.0 * g) - a_obj;
                let t_match = 2.0 * g / u;
                let t_stop = vo / -a_obj;
                if t_match <= t_stop {
                    a_match
                } else {
                    a_stop
                }
            } else {
                a_stop.min(-a_obj)
            }
        } else {
            let u = ve - vo;
            if u <= 0.0 {
                0.0
            } else {
                u * u / (2.0 * g) - a_obj
            }
        };
        if a.is_finite() {
            a.clamp(0.0, UNAVOIDABLE_DECEL)
        } else {
            UNAVOIDABLE_DECEL
        }
    }
}

/// First time the ego reaches the object, each moving as a stopping body.
fn first_contact(ego: Motion, obj: Motion) -> Option<f32> {
    let mut breaks = [0.0f32, f32::INFINITY, f32::INFINITY, f32::INFINITY];
    let mut n = 1;
    for t in [ego.stop_time(), obj.stop_time()].into_iter().flatten() {
        breaks[n] = t;
        n += 1;
    }
    // Three compare-swaps sort the four entries (unused ones are +∞ and stay last); core's
    // sort would leave bounds checks the panic-never check cannot see removed.
    for (i, j) in [(1, 2), (0, 1), (1, 2)] {
        if let (Some(&x), Some(&y)) = (breaks.get(i), breaks.get(j)) {
            if x.total_cmp(&y).is_gt() {
                breaks.swap(i, j);
            }
        }
    }
    for i in 0..n {
        let (ta, tb) = (breaks[i], breaks[i + 1]);
        let mid = if tb.is_finite() {
            0.5 * (ta + tb)
        } else {
            ta + 1.0
        };
        let (o0, o1, o2) = obj.coefficients(mid);
        let (e0, e1, e2) = ego.coefficients(mid);
        if let Some(t) = first_non_positive(o0 - e0, o1 - e1, o2 - e2, ta, tb) {
            return Some(t);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(range: f32, v_ego: f32, v_obj: f32, a_obj: f32) -> Longitudinal {
        Longitudinal {
            range,
            v_ego,
            a_ego: 0.0,
            v_obj,
            a_obj,
        }
    }

    #[test]
    fn constant_speed_ttc_is_range_over_closing() {
        let t = state(42.0, 20.0, 0.0, 0.0).ttc().unwrap();
        assert!((t - 2.1).abs() < 1e-4);
        assert_eq!(state(20.0, 20.0, 20.0, 0.0).ttc(), None);
        assert_eq!(state(20.0, 20.0, 25.0, 0.0).ttc(), None);
    }

    #[test]
    fn braking_lead_ttc_matches_closed_form() {
        // LVD: equal speeds, 30 m, lead at -0.3 g: 0.5·2.943·t² = 30.
        let t = state(30.0, 20.117, 20.117, -2.943).ttc().unwrap();
        assert!((t - libm::sqrtf(60.0 / 2.943)).abs() < 1e-3, "{t}");
    }

    #[test]
    fn stopped_lead_ttc_uses_rest_position() {
        // Lead at 10 m/s braking at -10 stops after 1 s and 5 m: rests at 15 m.
        let t = state(10.0, 5.0, 10.0, -10.0).ttc().unwrap();
        assert!((t - 3.0).abs() < 1e-3, "{t}");
    }

    #[test]
    fn required_decel_stationary_target() {
        let s = state(100.0, 20.0, 0.0, 0.0);
        let a = s.required_decel(1.0);
        assert!((a - 400.0 / (2.0 * 80.0)).abs() < 1e-3, "{a}");
        assert_eq!(
            state(10.0, 20.0, 0.0, 0.0).required_decel(1.0),
            UNAVOIDABLE_DECEL
        );
    }

    #[test]
    fn required_decel_slower_lead() {
        let s = state(40.0, 20.0, 10.0, 0.0);
        let a = s.required_decel(1.0);
        assert!((a - 100.0 / 60.0).abs() < 1e-3, "{a}");
        assert_eq!(state(40.0, 20.0, 20.0, 0.0).required_decel(1.4), 0.0);
        assert_eq!(state(40.0, 20.0, 25.0, 0.0).required_decel(1.4), 0.0);
    }

    /// Smallest gap when the ego brakes at `a` after `reaction`, by 1 ms simulation.
    fn min_gap(s: &Longitudinal, reaction: f32, a: f32) -> f32 {
        let (mut xe, mut ve, mut xo, mut vo) = (0.0f32, s.v_ego, s.range, s.v_obj);
        let mut min = s.range;
        let dt = 1e-3;
        for i in 0..30_000 {
            let t = i as f32 * dt;
            let ae = if t < reaction { 0.0 } else { -a };
            ve = (ve + ae * dt).max(0.0);
            vo = (vo + s.a_obj * dt).max(0.0);
            xe += ve * dt;
            xo += vo * dt;
            min = min.min(xo - xe);
        }
        min
    }

    #[test]
    fn required_decel_is_just_enough_for_braking_leads() {
        for (range, ve, vo, ao) in [
            (30.0, 20.0, 20.0, -3.0),
            (30.0, 20.0, 20.0, -6.0),
            (12.0, 13.9, 13.9, -6.0),
            (40.0, 20.0, 10.0, -2.0),
            (60.0, 25.0, 20.0, -1.0),
        ] {
            let s = state(range, ve, vo, ao);
            let a = s.required_decel(1.4);
            assert!(
                a > 0.0 && a < UNAVOIDABLE_DECEL,
                "{range} {ve} {vo} {ao}: {a}"
            );
            assert!(
                min_gap(&s, 1.4, a) > -0.1,
                "{range} {ve} {vo} {ao}: {a} not enough"
            );
            assert!(
                min_gap(&s, 1.4, 0.9 * a) < 0.0,
                "{range} {ve} {vo} {ao}: {a} too much"
            );
        }
    }

    #[test]
    fn oncoming_band_treated_as_stationary() {
        let s = state(50.0, 20.0, -0.25, 0.0);
        assert_eq!(s.closing_speed(), 20.0);
        assert!((s.ttc().unwrap() - 2.5).abs() < 1e-4);
    }
}
