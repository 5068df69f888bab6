//! The FCW and cut-in conditions of one object in one cycle: which level it would raise, and
//! which level it keeps alive (the looser hysteresis thresholds).
//!
//! F does not appear here: it is spatial and says nothing about *when*, so the time-aware
//! gate below decides the level, and F ranks the objects that pass it (see
//! [`crate::warn::select`]) and is reported in [`crate::Why::f`].

use crate::output::Level;

use super::assess::Assessment;
use super::config::WarnConfig;

/// The thresholds of one decision: the raise set, or the looser release set.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Thresholds {
    /// FCW `Warning` required deceleration, m/s².
    pub fcw_warning_decel: f32,
    /// FCW `Caution` required deceleration, m/s².
    pub fcw_caution_decel: f32,
    /// Cut-in criticality TTC, s.
    pub critical_ttc: f32,
    /// Cut-in criticality deceleration, m/s².
    pub critical_decel: f32,
    /// Cut-in `Warning` entry time, s.
    pub warning_time: f32,
    /// Cut-in `Warning` lateral gap at zero lateral speed, m.
    pub warning_gap: f32,
    /// Cut-in `Caution` entry time, s.
    pub caution_time: f32,
    /// Mode probability that marks an object as entering.
    pub enter_probability: f32,
    /// Lateral speed towards the corridor below which an object is not entering, m/s.
    pub min_lateral_speed: f32,
    /// Half-width of the corridor, m.
    pub corridor_half_width: f32,
}

/// How much the cut-in warning gap grows with the lateral speed above
/// [`WARNING_GAP_FREE_LATERAL_SPEED`], s: a fast cut-in crosses the last 0.6 m in 0.2 s, less
/// than two debounce cycles, so the gate opens earlier for it (1.8 m at 3 m/s, about 0.4 s
/// before the UN R157 point).
pub const WARNING_GAP_PER_LATERAL_SPEED: f32 = 0.6;

/// Lateral speed up to which the cut-in warning gap does not grow, m/s. A neighbour weaving
/// ±0.4 m in its lane moves at up to 1.26 m/s (2 s period) with its box turned towards the
/// ego; above this the widening is small enough that the weave never meets the gate (margin
/// 0.05 m at a 2 s period, 0.25 m at 3 s and more, see `docs/warnings.md`).
pub const WARNING_GAP_FREE_LATERAL_SPEED: f32 = 1.0;

impl Thresholds {
    /// The raise thresholds of a configuration, for a corridor of `half_width`.
    pub fn raise(cfg: &WarnConfig, half_width: f32) -> Self {
        Self {
            fcw_warning_decel: cfg.fcw_warning_decel,
            fcw_caution_decel: cfg.fcw_caution_decel,
            critical_ttc: cfg.cut_in_critical_ttc,
            critical_decel: cfg.cut_in_critical_decel,
            warning_time: cfg.cut_in_warning_time,
            warning_gap: cfg.cut_in_warning_gap,
            caution_time: cfg.cut_in_caution_time,
            enter_probability: cfg.mode_enter_probability,
            min_lateral_speed: cfg.min_lateral_speed,
            corridor_half_width: half_width,
        }
    }

    /// The release thresholds: every limit loosened by the release ratio, so a level drops
    /// only once its quantity has clearly left the raise region.
    pub fn release(cfg: &WarnConfig, half_width: f32) -> Self {
        let r = if cfg.release_ratio > 0.0 && cfg.release_ratio <= 1.0 {
            cfg.release_ratio
        } else {
            1.0
        };
        Self {
            fcw_warning_decel: cfg.fcw_warning_decel * r,
            fcw_caution_decel: cfg.fcw_caution_decel * r,
            critical_ttc: cfg.cut_in_critical_ttc / r,
            critical_decel: cfg.cut_in_critical_decel * r,
            warning_time: cfg.cut_in_warning_time / r,
            warning_gap: cfg.cut_in_warning_gap / r,
            caution_time: cfg.cut_in_caution_time / r,
            enter_probability: cfg.mode_enter_probability * r,
            min_lateral_speed: cfg.min_lateral_speed * r,
            corridor_half_width: half_width,
        }
    }

    /// The object passes the cut-in warning gate: it is about to enter the corridor. The gap
    /// allowance grows with the lateral speed above [`WARNING_GAP_FREE_LATERAL_SPEED`] only, so
    /// that a neighbour weaving in its lane never opens the gate by its lateral speed alone.
    pub fn entering_now(&self, a: &Assessment) -> bool {
        a.entry.is_some_and(|e| {
            let allowance = WARNING_GAP_PER_LATERAL_SPEED
                * (a.lateral_speed - WARNING_GAP_FREE_LATERAL_SPEED).max(0.0);
            e.time <= self.warning_time && a.gap <= self.warning_gap + allowance
        })
    }

    /// The FCW level the object asks for: it is in the corridor (or about to enter it) and
    /// the deceleration the ego needs after the reaction time reaches the threshold.
    pub fn fcw(&self, a: &Assessment) -> Level {
        if !(a.long.range > 0.0 && (a.in_corridor() || self.entering_now(a))) {
            return Level::Off;
        }
        if a.required_decel >= self.fcw_warning_decel {
            Level::Warning
        } else if a.required_decel >= self.fcw_caution_decel {
            Level::Caution
        } else {
            Level::Off
        }
    }

    /// The cut-in level the object asks for: it is outside the corridor, moving into it ahead
    /// of the ego, and will be critical once in it. `holding` also accepts an object that has
    /// already entered and is critical now, to keep a raised cut-in warning alive.
    pub fn cut_in(&self, a: &Assessment, holding: bool) -> Level {
        // UN R157 defines cut-ins by vehicles travelling the ego's way; an oncoming object in
        // the path is the FCW's business.
        if a.long.v_obj < 0.0 {
            return Level::Off;
        }
        if let Some(e) = a.entry {
            if !e.is_critical(self.critical_ttc, self.critical_decel) {
                return Level::Off;
            }
            if self.entering_now(a) {
                return Level::Warning;
            }
            if e.time <= self.caution_time || a.modes_enter >= self.enter_probability {
                return Level::Caution;
            }
            return Level::Off;
        }
        let critical_now = a.long.range > 0.0
            && (a.ttc.is_some_and(|t| t < self.critical_ttc)
                || a.long.required_decel(0.0) > self.critical_decel);
        if !critical_now {
            return Level::Off;
        }
        // A turned box (a slow car cutting in steeply) has its front corner in the corridor
        // while its rear-face centre is still outside: the cut-in is under way now.
        let entering_inside = a.gap <= 0.0
            && a.lateral_speed >= self.min_lateral_speed
            && libm::fabsf(a.at.d) > self.corridor_half_width;
        if a.gap <= 0.0 && (holding || entering_inside) {
            return Level::Warning;
        }
        if a.gap > 0.0 && a.modes_enter >= self.enter_probability {
            return Level::Caution;
        }
        Level::Off
    }
}
