//! Debounce and hysteresis of one warning: a level is raised only after its condition held
//! for `raise_cycles` consecutive fresh cycles, and dropped only after the (looser) release
//! condition failed for `release_cycles` consecutive cycles and the level was shown for at
//! least `min_hold_time`.

use crate::output::Level;
use crate::time::Timestamp;

use super::config::WarnConfig;

/// The debounce state of one warning.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Debounce {
    level: Level,
    caution_cycles: u8,
    warning_cycles: u8,
    release_cycles: u8,
    shown_since: Timestamp,
}

impl Debounce {
    /// Off, with no history.
    pub const fn new() -> Self {
        Self {
            level: Level::Off,
            caution_cycles: 0,
            warning_cycles: 0,
            release_cycles: 0,
            shown_since: Timestamp(0),
        }
    }

    /// The current level.
    pub fn level(&self) -> Level {
        self.level
    }

    /// Forgets everything: used when inputs are unusable, so that a warning after recovery
    /// needs a full debounce on fresh data again.
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// One fresh cycle. `raise` is the highest level whose raise condition holds this cycle;
    /// `hold` the highest level whose release condition does not (so `hold >= raise`).
    /// Returns the new level.
    pub fn update(&mut self, raise: Level, hold: Level, now: Timestamp, cfg: &WarnConfig) -> Level {
        let hold = hold.max(raise);
        self.caution_cycles = bump(self.caution_cycles, raise >= Level::Caution);
        self.warning_cycles = bump(self.warning_cycles, raise >= Level::Warning);
        let need = cfg.raise_cycles.max(1);
        // Escalating from a shown Caution to Warning takes one cycle: the debounce exists to
        // reject a ghost, and a shown Caution has already confirmed the object over `need`
        // cycles. A fast cut-in crosses the last metre to the UN R157 point in about one
        // radar cycle, so a second Warning cycle would come too late.
        let need_warning = if self.level >= Level::Caution {
            1
        } else {
            need
        };
        let debounced = if self.warning_cycles >= need_warning {
            Level::Warning
        } else if self.caution_cycles >= need {
            Level::Caution
        } else {
            Level::Off
        };
        if debounced > self.level {
            self.level = debounced;
            self.shown_since = now;
            self.release_cycles = 0;
            return self.level;
        }
        if hold >= self.level {
            self.release_cycles = 0;
            return self.level;
        }
        self.release_cycles = bump(self.release_cycles, true);
        let shown = now.seconds_since(self.shown_since);
        if self.release_cycles >= cfg.release_cycles.max(1) && shown >= cfg.min_hold_time {
            self.level = hold.max(debounced);
            self.release_cycles = 0;
            self.shown_since = now;
        }
        self.level
    }
}

fn bump(count: u8, condition: bool) -> u8 {
    if condition {
        count.saturating_add(1)
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(ms: u64) -> Timestamp {
        Timestamp::from_millis(ms)
    }

    #[test]
    fn single_cycle_ghost_never_raises() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(0), &cfg),
            Level::Off
        );
        assert_eq!(d.update(Level::Off, Level::Off, t(70), &cfg), Level::Off);
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(140), &cfg),
            Level::Off
        );
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(210), &cfg),
            Level::Warning
        );
    }

    #[test]
    fn warning_escalates_from_a_shown_caution_in_one_cycle() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        d.update(Level::Caution, Level::Caution, t(0), &cfg);
        assert_eq!(
            d.update(Level::Caution, Level::Caution, t(70), &cfg),
            Level::Caution
        );
        // The Caution shown confirms the object: one Warning cycle escalates.
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(140), &cfg),
            Level::Warning
        );
    }

    #[test]
    fn warning_from_off_still_needs_the_full_debounce() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        // One Warning cycle straight from Off is a possible ghost: nothing is shown yet.
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(0), &cfg),
            Level::Off
        );
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(70), &cfg),
            Level::Warning
        );
    }

    #[test]
    fn release_needs_cycles_and_hold_time() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        d.update(Level::Warning, Level::Warning, t(0), &cfg);
        d.update(Level::Warning, Level::Warning, t(70), &cfg);
        // Condition gone at once: still held until 1.0 s after raising at 70 ms.
        let mut now = 140;
        while now < 1070 {
            assert_eq!(
                d.update(Level::Off, Level::Off, t(now), &cfg),
                Level::Warning,
                "{now}"
            );
            now += 70;
        }
        assert_eq!(d.update(Level::Off, Level::Off, t(now), &cfg), Level::Off);
    }

    #[test]
    fn hold_condition_keeps_level() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        d.update(Level::Caution, Level::Caution, t(0), &cfg);
        d.update(Level::Caution, Level::Caution, t(70), &cfg);
        for i in 2..100 {
            assert_eq!(
                d.update(Level::Off, Level::Caution, t(i * 70), &cfg),
                Level::Caution
            );
        }
    }

    #[test]
    fn reset_forgets() {
        let cfg = WarnConfig::DEFAULT;
        let mut d = Debounce::new();
        d.update(Level::Warning, Level::Warning, t(0), &cfg);
        d.update(Level::Warning, Level::Warning, t(70), &cfg);
        d.reset();
        assert_eq!(d.level(), Level::Off);
        assert_eq!(
            d.update(Level::Warning, Level::Warning, t(140), &cfg),
            Level::Off
        );
    }
}
