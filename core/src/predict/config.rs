//! The kinematic predictor's constants, each with the reason for its default.

use crate::capacity::MAX_PATH_POINTS;
use crate::predict::error::{ConfigField, PredictError};

/// Configuration of [`crate::predict::KinematicPredictor`]. [`KinematicConfig::DEFAULT`] holds
/// the documented defaults; docs/predictor.md ("Kinematic modes") explains the model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct KinematicConfig {
    /// Prediction horizon, s. Default 6 s: the paper's look-ahead t_la, so object paths and
    /// the ego path cover the same time.
    pub horizon: f32,
    /// Finest sampling step, s: a mode never has more than horizon/step + 1 points (default
    /// 0.5 s, 13 points), and has fewer when `path_tolerance` allows.
    pub step: f32,
    /// Largest distance, m, between an exact mode curve and the polyline that represents it.
    /// Default 0.05 m: a tenth of the field's initial width c = 0.5 m (Table II), so the
    /// polyline moves the field by far less than its own cross-section.
    pub path_tolerance: f32,
    /// Lane width, m. Default 3.5 m, the UN R157 reference scenarios' lane.
    pub lane_width: f32,
    /// Largest |curvature| of the ego path taken as the road's, 1/m. Default 0.02 (a 50 m
    /// radius, a tight motorway ramp): tighter than that, the ego is turning off the road
    /// (junction, parking), its path says nothing about where other traffic goes, and the road
    /// is taken as straight.
    pub max_road_curvature: f32,
    /// Ground speed, m/s, below which an object is stationary and gets one zero-length mode.
    /// Default 0.5 m/s: two steps of the ARS408's 0.25 m/s velocity resolution, so quantisation
    /// noise alone never makes a parked car "move".
    pub stationary_speed: f32,
    /// The same threshold when the radar itself classifies the object as stationary, stopped,
    /// stationary candidate or crossing-stationary. Default 1.0 m/s: the radar's own
    /// multi-cycle judgement is trusted over up to four velocity steps of noise.
    pub stationary_speed_dyn_prop: f32,
    /// Speed along the road, m/s, below which an object is not treated as following lanes
    /// (no lane-follow, lane-change or along-road braking modes; its measured motion is
    /// extrapolated instead). Default 2 m/s: a sinusoidal lane change of 3.5 m needs forward
    /// travel; slower than that the object is crossing, manoeuvring or walking.
    pub lane_min_speed: f32,
    /// Lane changes are predicted for objects at most this many lanes from the ego lane.
    /// Default 2: a change from lane ±2 reaches the lane next to the ego; changes further out
    /// cannot reach the ego lane within the horizon, and skipping them saves their cost.
    pub lane_change_lanes: u8,
    /// Peak lateral speed of a lane change nobody has started yet, m/s. Default 1.0 m/s:
    /// inside UN R157's 0.5–3 m/s range, giving a 5.5 s change across a 3.5 m lane.
    pub lane_change_peak_speed: f32,
    /// Largest peak lateral speed, m/s, however fast the object already moves sideways.
    /// Default 3.0 m/s, the top of UN R157's range.
    pub lane_change_max_peak_speed: f32,
    /// Shortest lane-change duration, s. Default 1.0 s: a 1.75 m change at 3 m/s peak takes
    /// 0.92 s; nothing faster is a lane change.
    pub lane_change_min_duration: f32,
    /// Constant deceleration of the braking mode, m/s². Default 6 m/s²: Euro NCAP CCRb's hard
    /// case and the braking of UN R157's criticality rule.
    pub brake_decel: f32,
    /// Largest forward acceleration extrapolated by the measured-dynamics mode, m/s². Default
    /// 4 m/s²: about the best a road car sustains; a larger reading is noise.
    pub max_accel: f32,
    /// Largest deceleration extrapolated, m/s². Default 10 m/s², about 1 g, the tyre limit.
    pub max_decel: f32,
    /// Largest lateral acceleration turned into a turn rate, m/s². Default 8 m/s², about 0.8 g.
    pub max_lateral_accel: f32,
    /// Lateral speed towards a lane, m/s, at which a change to it is as likely as not.
    /// Default 0.5 m/s, the slowest UN R157 cut-in.
    pub lateral_speed_midpoint: f32,
    /// Width of the logistic in lateral speed, m/s. Default 0.15 m/s: in-lane weaving at
    /// 0.2 m/s gives 12 % of the rise, a 0.8 m/s drift 88 %.
    pub lateral_speed_scale: f32,
    /// Lead time, s, by which the measured lateral acceleration extrapolates the lateral
    /// speed for the probability model. Default 0.5 s: about one radar-filter time constant, so
    /// an onset counts before the velocity shows it, but acceleration noise stays damped.
    pub lateral_accel_lead: f32,
    /// Weight of the heading-implied lateral speed against the measured lateral velocity when a
    /// heading is reported. Default 0.5: the two are independent measurements of about equal
    /// quality, so they are averaged.
    pub heading_weight: f32,
    /// Probability of a lane change with no lateral motion at all. Default 0.02: a car changes
    /// lane every few kilometres, a few per cent per 6 s.
    pub lane_change_prior: f32,
    /// Probability of a lane change at full lateral speed. Default 0.8: even a fast drift can
    /// be a swerve that returns, so the lane-follow mode keeps weight.
    pub lane_change_max: f32,
    /// Probability of hard braking with no measured deceleration. Default 0.05.
    pub brake_prior: f32,
    /// Added braking probability at strong measured deceleration. Default 0.3.
    pub brake_gain: f32,
    /// Measured deceleration, m/s², at which half of `brake_gain` is added. Default 3 m/s²:
    /// beyond comfortable braking (about 2 m/s²), so the driver is stopping.
    pub brake_decel_midpoint: f32,
    /// Width of that logistic, m/s². Default 0.5 m/s².
    pub brake_decel_scale: f32,
    /// Probability of the measured-dynamics (constant acceleration, constant turn rate) mode
    /// for lane-following objects. Default 0.1: it is the raw extrapolation that the
    /// lane-follow mode corrects for road curvature, kept as a minority hypothesis.
    pub turn_weight: f32,
    /// Smallest weight of the lane-follow mode before normalisation. Default 0.05.
    pub lane_follow_min: f32,
}

impl KinematicConfig {
    /// The documented defaults.
    pub const DEFAULT: KinematicConfig = KinematicConfig {
        horizon: 6.0,
        step: 0.5,
        path_tolerance: 0.05,
        lane_width: 3.5,
        max_road_curvature: 0.02,
        stationary_speed: 0.5,
        stationary_speed_dyn_prop: 1.0,
        lane_min_speed: 2.0,
        lane_change_lanes: 2,
        lane_change_peak_speed: 1.0,
        lane_change_max_peak_speed: 3.0,
        lane_change_min_duration: 1.0,
        brake_decel: 6.0,
        max_accel: 4.0,
        max_decel: 10.0,
        max_lateral_accel: 8.0,
        lateral_speed_midpoint: 0.5,
        lateral_speed_scale: 0.15,
        lateral_accel_lead: 0.5,
        heading_weight: 0.5,
        lane_change_prior: 0.02,
        lane_change_max: 0.8,
        brake_prior: 0.05,
        brake_gain: 0.3,
        brake_decel_midpoint: 3.0,
        brake_decel_scale: 0.5,
        turn_weight: 0.1,
        lane_follow_min: 0.05,
    };

    /// The largest number of segments a mode may have: horizon/step, and never more than a
    /// [`crate::Path`] holds.
    pub fn max_segments(&self) -> usize {
        crate::predict::trig::ceil_count(self.horizon / self.step, MAX_PATH_POINTS - 1)
    }

    /// Checks every constant is finite and in a range where the model makes sense.
    pub fn validate(&self) -> Result<(), PredictError> {
        let within = |v: f32, lo: f32, hi: f32| v.is_finite() && v >= lo && v <= hi;
        let checks = [
            (within(self.horizon, 0.1, 30.0), ConfigField::Horizon),
            (
                within(self.step, 0.01, 30.0) && self.step <= self.horizon,
                ConfigField::Step,
            ),
            (
                within(self.path_tolerance, 1e-3, 1.0),
                ConfigField::PathTolerance,
            ),
            (within(self.lane_width, 1.0, 10.0), ConfigField::LaneWidth),
            (
                within(self.max_road_curvature, 0.0, 1.0),
                ConfigField::MaxRoadCurvature,
            ),
            (
                within(self.stationary_speed, 0.0, 10.0)
                    && within(self.stationary_speed_dyn_prop, 0.0, 10.0),
                ConfigField::StationarySpeed,
            ),
            (within(self.brake_decel, 0.1, 20.0), ConfigField::BrakeDecel),
            (
                within(self.lane_min_speed, 0.0, 50.0)
                    && within(self.lane_change_peak_speed, 0.1, 10.0)
                    && within(self.lane_change_max_peak_speed, 0.1, 10.0)
                    && self.lane_change_peak_speed <= self.lane_change_max_peak_speed
                    && within(self.lane_change_min_duration, 0.1, 30.0),
                ConfigField::LaneChangeShape,
            ),
            (
                within(self.max_accel, 0.0, 20.0)
                    && within(self.max_decel, 0.0, 20.0)
                    && within(self.max_lateral_accel, 0.0, 20.0),
                ConfigField::Limits,
            ),
            (
                within(self.lateral_speed_midpoint, -10.0, 10.0)
                    && within(self.lateral_speed_scale, 1e-3, 10.0)
                    && within(self.lateral_accel_lead, 0.0, 10.0)
                    && within(self.heading_weight, 0.0, 1.0)
                    && within(self.lane_change_prior, 0.0, 1.0)
                    && within(self.lane_change_max, self.lane_change_prior, 1.0)
                    && within(self.brake_prior, 0.0, 1.0)
                    && within(self.brake_gain, 0.0, 1.0)
                    && within(self.brake_decel_midpoint, -20.0, 20.0)
                    && within(self.brake_decel_scale, 1e-3, 20.0)
                    && within(self.turn_weight, 0.0, 1.0)
                    && within(self.lane_follow_min, 1e-3, 1.0),
                ConfigField::Probability,
            ),
        ];
        for (ok, field) in checks {
            if !ok {
                return Err(PredictError::InvalidConfig(field));
            }
        }
        Ok(())
    }
}

impl Default for KinematicConfig {
    fn default() -> Self {
        Self::DEFAULT
    }
}
