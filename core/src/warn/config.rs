//! Every threshold of the warning decision, with the reason for its default value.
//!
//! The full derivation of each default is in `docs/warnings.md`; the doc comment of each field
//! gives the short reason. Times are in seconds and measured with `now` differences, never by
//! counting cycles, except the debounce and release counts, which count radar cycles because a
//! cycle is one independent measurement.

/// Default of [`WarnConfig::max_risk_objects`]: the count whose worst-case F cost (6 modes at
/// full path points each) keeps a 64-object step within the Cortex-M7 budget of 4,000,000
/// instructions, measured by `tests/firmware/run.sh` (`docs/timing.md`).
pub const MAX_RISK_OBJECTS: u8 = 4;

/// Default of [`WarnConfig::risk_work_units`]: see there. Calibrated on the firmware rig
/// (`docs/timing.md`, "Bounded by construction").
pub const RISK_WORK_UNITS: u32 = 5500;

/// Configuration of the warning decisions.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct WarnConfig {
    /// Lowest ego speed at which warnings are live, m/s. FMVSS 127 requires FCW above
    /// 10 km/h.
    pub min_speed: f32,
    /// Highest ego speed at which warnings are live, m/s. FMVSS 127 requires FCW below
    /// 145 km/h.
    pub max_speed: f32,
    /// An input older than this is stale, s. Two ARS408 cycles are 120–150 ms; 0.2 s accepts
    /// one late cycle plus bus jitter and refuses anything older.
    pub input_timeout: f32,
    /// Objects whose probability of existence is below this are ignored. 0.75 is the lower
    /// edge of the ARS408 "< 90 %" bin: objects the radar rates below 75 % (trench plates,
    /// ghost targets) never warn. Objects without quality information count as existing.
    pub min_prob_exist: f32,
    /// Half-width of the ego's predicted corridor beyond the ego's own half-width, m. 0.3 m
    /// covers the NHTSA lateral tolerance of the lead (±0.6 m, shared with the lead's own
    /// half-width) while keeping the corridor edge 1 m inside a car parked 4.5 m apart from
    /// its twin across the ego lane.
    pub corridor_margin: f32,
    /// Driver reaction time assumed by the required deceleration, s. The Euro NCAP robot
    /// driver starts braking 1.2 s after the warning and reaches full deceleration 0.2 s later;
    /// 1.4 s covers both.
    pub reaction_time: f32,
    /// FCW `Warning` when the required deceleration after the reaction time reaches this,
    /// m/s². Below the 4 m/s² of the Euro NCAP robot driver, so that the robot's braking
    /// avoids the impact, and well below ISO 15623's 0.68 g ceiling.
    pub fcw_warning_decel: f32,
    /// FCW `Caution` when the required deceleration reaches this, m/s². Comfortable braking
    /// (about 0.2 g): the driver should pay attention, not yet brake hard.
    pub fcw_caution_decel: f32,
    /// Cut-in: the target is critical once in the corridor when its TTC is below this, s.
    /// The definition is 3 s; the extra 0.5 s covers the radar's ±0.1 m/s closing-speed
    /// noise at small closing speeds (4 % of 2.8 m/s, 0.1 s of TTC) and the error of predicting
    /// the entry moment with a constant lateral speed.
    pub cut_in_critical_ttc: f32,
    /// Cut-in: the target is critical once in the corridor when the deceleration the ego
    /// needs (no reaction time, the definition of the cut-in protocol) exceeds this, m/s².
    pub cut_in_critical_decel: f32,
    /// Cut-in `Warning` when the target is predicted to enter the corridor within this, s.
    /// UN R157 recognises the cut-in 0.3 m inside the lane; at the slowest protocol lateral
    /// speed (0.5 m/s) that point is about 0.45 s before corridor entry, and the radar's lateral
    /// speed (±0.1 m/s noise, 0.25 m/s steps) can read half the truth, doubling the predicted
    /// time: 1.5 s keeps the gate open there. Weaving neighbours are kept out by the gap gate,
    /// not by this one.
    pub cut_in_warning_time: f32,
    /// Cut-in `Warning` also needs the target's near edge within this of the corridor, m. A
    /// neighbour weaving ±0.4 m in a 3.5 m lane never comes closer than about 1 m; a real
    /// cut-in is 0.2 m from the corridor when it is 0.3 m inside the lane.
    pub cut_in_warning_gap: f32,
    /// Cut-in `Caution` when the target is predicted to enter within this, s.
    pub cut_in_caution_time: f32,
    /// Lateral speed towards the corridor below which an object is not entering it, m/s.
    /// One quantisation step of the radar's lateral speed (0.25 m/s) is noise.
    pub min_lateral_speed: f32,
    /// Predicted modes whose summed probability of entering the corridor reaches this mark
    /// the object as entering (`ObjectRisk::in_path`), and allow a cut-in `Caution`.
    pub mode_enter_probability: f32,
    /// Consecutive cycles a level's condition must hold before the level is raised (debounce):
    /// 2 cycles are 120–150 ms at ARS408 rates, enough to reject a single-cycle ghost.
    pub raise_cycles: u8,
    /// Objects per cycle for which F is computed, the most threatening first (see
    /// `Engine::risk_levels`). F ranks and names the objects the kinematic gate passes, and
    /// one cycle rarely has more than a few; the cap bounds the worst-case step to the
    /// firmware budget (`docs/timing.md`).
    pub max_risk_objects: u8,
    /// Work for all F searches of one cycle, in units of about one evaluation of the product
    /// (`grid::max_product_within`), shared in threat order. A search that runs out stops
    /// its coarse pass and reports the best value found, with `ObjectRisk::f_complete`
    /// false. This is what bounds a step's cost for any scene: a search's cost is otherwise
    /// set by how loose its bounds are over the region, which no object count limits.
    pub risk_work_units: u32,
    /// Consecutive cycles a level's release condition must hold before the level drops
    /// (hysteresis in time): 3 cycles, 180–225 ms.
    pub release_cycles: u8,
    /// A raised level is held at least this long, s, so a driver always perceives it.
    pub min_hold_time: f32,
    /// Release thresholds are this fraction of the raise thresholds (hysteresis in value):
    /// a level drops only when its quantity has clearly left the raise region.
    pub release_ratio: f32,
    /// Time constant of the low-pass filter on the ego acceleration derived from the speed,
    /// s. 0.5 s smooths the 0.02 m/s speed quantisation (0.3 m/s² per 70 ms) while following
    /// a braking onset within a second.
    pub ego_accel_time_constant: f32,
}

impl WarnConfig {
    /// The defaults, with the reasons given on each field.
    pub const DEFAULT: WarnConfig = WarnConfig {
        min_speed: 10.0 / 3.6,
        max_speed: 145.0 / 3.6,
        input_timeout: 0.2,
        min_prob_exist: 0.75,
        corridor_margin: 0.3,
        reaction_time: 1.4,
        fcw_warning_decel: 3.5,
        fcw_caution_decel: 2.0,
        cut_in_critical_ttc: 3.5,
        cut_in_critical_decel: 3.0,
        cut_in_warning_time: 1.5,
        cut_in_warning_gap: 0.6,
        cut_in_caution_time: 2.0,
        min_lateral_speed: 0.25,
        mode_enter_probability: 0.5,
        raise_cycles: 2,
        max_risk_objects: MAX_RISK_OBJECTS,
        risk_work_units: RISK_WORK_UNITS,
        release_cycles: 3,
        min_hold_time: 1.0,
        release_ratio: 0.8,
        ego_accel_time_constant: 0.5,
    };
}

impl Default for WarnConfig {
    fn default() -> Self {
        Self::DEFAULT
    }
}
