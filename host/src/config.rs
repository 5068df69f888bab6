//! The vehicle configuration (`--vehicle <TOML>`): the ego vehicle, the radar mounting and
//! the warning thresholds and timeouts.
//!
//! Every field has a default (the values in `fixtures/vehicles/default.toml`) and a range. A
//! value outside its range, a misspelt field or a wrong type is rejected with the field's
//! dotted name, so a calibration engineer sees `warning.fcw_warning_decel = 12 is outside the
//! allowed range 0.5..=10 m/s²` instead of a silently clamped value.

use std::fmt;
use std::path::Path;

use edrf_core::{ObjectClass, VehicleParams, WarnConfig};
use serde::Deserialize;

/// The whole file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleConfig {
    /// The ego vehicle.
    pub vehicle: Vehicle,
    /// The radar.
    pub radar: Radar,
    /// Warning thresholds.
    pub warning: Thresholds,
    /// Input timeouts.
    pub timeouts: Timeouts,
}

/// `[vehicle]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Vehicle {
    /// Wheelbase, m.
    pub wheelbase: f32,
    /// Mass, kg.
    pub mass: f32,
    /// Class, for the virtual mass's type factor.
    pub class: ClassName,
    /// Overall length, m.
    pub length: f32,
    /// Overall width, m.
    pub width: f32,
    /// Rear axle to front bumper, m.
    pub front_overhang_from_rear_axle: f32,
}

impl Default for Vehicle {
    fn default() -> Self {
        let p = VehicleParams::PASSENGER_CAR;
        Self {
            wheelbase: p.wheelbase,
            mass: p.mass,
            class: ClassName::Car,
            length: p.length,
            width: p.width,
            front_overhang_from_rear_axle: p.front_overhang_from_rear_axle,
        }
    }
}

/// The vehicle classes a configuration may name.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ClassName {
    /// Passenger car.
    Car,
    /// Truck or bus.
    Truck,
    /// Motorcycle.
    Motorcycle,
}

impl From<ClassName> for ObjectClass {
    fn from(c: ClassName) -> Self {
        match c {
            ClassName::Car => ObjectClass::Car,
            ClassName::Truck => ObjectClass::Truck,
            ClassName::Motorcycle => ObjectClass::Motorcycle,
        }
    }
}

/// `[radar]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Radar {
    /// ARS408 sensor ID, 0…7: the object-list IDs are offset by `sensor_id · 0x10`.
    pub sensor_id: u8,
    /// Radar position forward of the rear axle, m.
    pub mount_x: f32,
    /// Radar position left of the centre line, m.
    pub mount_y: f32,
    /// Radar boresight yaw relative to the vehicle axis, degrees, positive left.
    pub mount_yaw_deg: f32,
}

impl Default for Radar {
    fn default() -> Self {
        Self {
            sensor_id: 0,
            mount_x: VehicleParams::PASSENGER_CAR.front_overhang_from_rear_axle,
            mount_y: 0.0,
            mount_yaw_deg: 0.0,
        }
    }
}

/// `[warning]`: the FCW and cut-in thresholds a calibration engineer tunes. Each maps onto
/// the core's [`WarnConfig`] field of the same meaning (see `core/src/warn/config.rs` for the
/// reason behind each default); the rest of `WarnConfig` keeps the core's defaults.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Thresholds {
    /// Lowest ego speed with live warnings, km/h.
    pub min_speed_kmh: f32,
    /// Highest ego speed with live warnings, km/h.
    pub max_speed_kmh: f32,
    /// Driver reaction time assumed by the required deceleration, s.
    pub reaction_time: f32,
    /// FCW caution when the required deceleration reaches this, m/s².
    pub fcw_caution_decel: f32,
    /// FCW warning when the required deceleration reaches this, m/s².
    pub fcw_warning_decel: f32,
    /// Cut-in: an object in the corridor is critical below this TTC, s.
    pub cut_in_critical_ttc: f32,
    /// Cut-in caution when the object is predicted to enter the corridor within this, s.
    pub cut_in_caution_time: f32,
    /// Cut-in warning when the object is predicted to enter the corridor within this, s.
    pub cut_in_warning_time: f32,
    /// Objects below this probability of existence are ignored, 0…1.
    pub min_prob_exist: f32,
    /// Corridor half-width beyond the ego's own half-width, m.
    pub corridor_margin: f32,
    /// Consecutive cycles a condition must hold before a level rises.
    pub raise_cycles: u8,
    /// Consecutive cycles a release condition must hold before a level drops.
    pub release_cycles: u8,
    /// Shortest time a raised level is held, s.
    pub min_hold_time: f32,
}

impl Default for Thresholds {
    fn default() -> Self {
        let w = WarnConfig::DEFAULT;
        Self {
            min_speed_kmh: w.min_speed * 3.6,
            max_speed_kmh: w.max_speed * 3.6,
            reaction_time: w.reaction_time,
            fcw_caution_decel: w.fcw_caution_decel,
            fcw_warning_decel: w.fcw_warning_decel,
            cut_in_critical_ttc: w.cut_in_critical_ttc,
            cut_in_caution_time: w.cut_in_caution_time,
            cut_in_warning_time: w.cut_in_warning_time,
            min_prob_exist: w.min_prob_exist,
            corridor_margin: w.corridor_margin,
            raise_cycles: w.raise_cycles,
            release_cycles: w.release_cycles,
            min_hold_time: w.min_hold_time,
        }
    }
}

/// `[timeouts]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Timeouts {
    /// Ego speed or yaw rate older than this is stale (the engine's input timeout), ms.
    pub ego_ms: u32,
    /// No engine step for this long (the radar fell silent): the watchdog steps the engine
    /// without a snapshot, so the status frame keeps reporting, ms.
    pub object_list_ms: u32,
    /// A radar cycle not complete this long after its 0x60A is dropped, ms.
    pub cycle_ms: u32,
}

impl Default for Timeouts {
    fn default() -> Self {
        // ego_ms is the core's input timeout (0.2 s); 250 ms is between three and four
        // ARS408 cycles; 100 ms is the assembler's cycle timeout (a full 100-object cycle
        // takes ~60 ms at 500 kbit/s).
        Self {
            ego_ms: (WarnConfig::DEFAULT.input_timeout * 1000.0).round() as u32,
            object_list_ms: 250,
            cycle_ms: 100,
        }
    }
}

/// Why a configuration was rejected.
#[derive(Debug)]
pub enum ConfigError {
    /// The file could not be read.
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// Not valid TOML for this schema (unknown field, wrong type, …).
    Syntax {
        /// The file.
        path: String,
        /// The parser's message, which names the field and the line.
        message: String,
    },
    /// A value outside its allowed range.
    OutOfRange {
        /// Dotted field name, e.g. `vehicle.wheelbase`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Smallest allowed.
        min: f64,
        /// Largest allowed.
        max: f64,
        /// Unit, for the message.
        unit: &'static str,
    },
    /// Two values that are each in range but contradict each other.
    Inconsistent {
        /// Dotted field name of the value that must change.
        field: &'static str,
        /// What must hold.
        rule: &'static str,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Io { path, source } => write!(f, "{path}: {source}"),
            ConfigError::Syntax { path, message } => {
                write!(f, "{path}: {}", message.trim_end().replace('\n', " "))
            }
            ConfigError::OutOfRange {
                field,
                value,
                min,
                max,
                unit,
            } => write!(
                f,
                "{field} = {value} is outside the allowed range {min}..={max}{}{unit}",
                if unit.is_empty() { "" } else { " " }
            ),
            ConfigError::Inconsistent { field, rule } => write!(f, "{field}: {rule}"),
        }
    }
}

impl std::error::Error for ConfigError {}

impl VehicleConfig {
    /// Reads and validates a file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: shown.clone(),
            source,
        })?;
        Self::parse(&text, &shown)
    }

    /// Parses and validates TOML text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let cfg: VehicleConfig = toml::from_str(text).map_err(|e| ConfigError::Syntax {
            path: origin.to_string(),
            message: e.to_string(),
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every range and cross-field rule.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let v = &self.vehicle;
        let r = &self.radar;
        let w = &self.warning;
        let t = &self.timeouts;
        range("vehicle.wheelbase", v.wheelbase, 1.0, 8.0, "m")?;
        range("vehicle.mass", v.mass, 100.0, 60_000.0, "kg")?;
        range("vehicle.length", v.length, 1.5, 25.0, "m")?;
        range("vehicle.width", v.width, 0.5, 3.0, "m")?;
        range(
            "vehicle.front_overhang_from_rear_axle",
            v.front_overhang_from_rear_axle,
            0.0,
            20.0,
            "m",
        )?;
        if v.wheelbase >= v.length {
            return Err(ConfigError::Inconsistent {
                field: "vehicle.wheelbase",
                rule: "must be shorter than vehicle.length",
            });
        }
        range("radar.sensor_id", f32::from(r.sensor_id), 0.0, 7.0, "")?;
        range("radar.mount_x", r.mount_x, -5.0, 20.0, "m")?;
        range("radar.mount_y", r.mount_y, -2.0, 2.0, "m")?;
        range("radar.mount_yaw_deg", r.mount_yaw_deg, -90.0, 90.0, "deg")?;
        range("warning.min_speed_kmh", w.min_speed_kmh, 0.0, 100.0, "km/h")?;
        range(
            "warning.max_speed_kmh",
            w.max_speed_kmh,
            20.0,
            250.0,
            "km/h",
        )?;
        if w.min_speed_kmh >= w.max_speed_kmh {
            return Err(ConfigError::Inconsistent {
                field: "warning.min_speed_kmh",
                rule: "must be below warning.max_speed_kmh",
            });
        }
        range("warning.reaction_time", w.reaction_time, 0.0, 3.0, "s")?;
        range(
            "warning.fcw_caution_decel",
            w.fcw_caution_decel,
            0.5,
            10.0,
            "m/s²",
        )?;
        range(
            "warning.fcw_warning_decel",
            w.fcw_warning_decel,
            0.5,
            10.0,
            "m/s²",
        )?;
        if w.fcw_caution_decel > w.fcw_warning_decel {
            return Err(ConfigError::Inconsistent {
                field: "warning.fcw_caution_decel",
                rule: "must not exceed warning.fcw_warning_decel",
            });
        }
        range(
            "warning.cut_in_critical_ttc",
            w.cut_in_critical_ttc,
            0.5,
            10.0,
            "s",
        )?;
        range(
            "warning.cut_in_caution_time",
            w.cut_in_caution_time,
            0.1,
            10.0,
            "s",
        )?;
        range(
            "warning.cut_in_warning_time",
            w.cut_in_warning_time,
            0.1,
            10.0,
            "s",
        )?;
        if w.cut_in_warning_time > w.cut_in_caution_time {
            return Err(ConfigError::Inconsistent {
                field: "warning.cut_in_warning_time",
                rule: "must not exceed warning.cut_in_caution_time",
            });
        }
        range("warning.min_prob_exist", w.min_prob_exist, 0.0, 1.0, "")?;
        range("warning.corridor_margin", w.corridor_margin, 0.0, 2.0, "m")?;
        range(
            "warning.raise_cycles",
            f32::from(w.raise_cycles),
            1.0,
            10.0,
            "cycles",
        )?;
        range(
            "warning.release_cycles",
            f32::from(w.release_cycles),
            1.0,
            20.0,
            "cycles",
        )?;
        range("warning.min_hold_time", w.min_hold_time, 0.0, 5.0, "s")?;
        range_u("timeouts.ego_ms", t.ego_ms, 20, 2000, "ms")?;
        range_u("timeouts.object_list_ms", t.object_list_ms, 50, 2000, "ms")?;
        range_u("timeouts.cycle_ms", t.cycle_ms, 10, 1000, "ms")?;
        Ok(())
    }

    /// The core's warning configuration: its defaults with this file's thresholds.
    pub fn warn_config(&self) -> WarnConfig {
        let w = &self.warning;
        WarnConfig {
            min_speed: w.min_speed_kmh / 3.6,
            max_speed: w.max_speed_kmh / 3.6,
            input_timeout: self.timeouts.ego_ms as f32 / 1000.0,
            min_prob_exist: w.min_prob_exist,
            corridor_margin: w.corridor_margin,
            reaction_time: w.reaction_time,
            fcw_warning_decel: w.fcw_warning_decel,
            fcw_caution_decel: w.fcw_caution_decel,
            cut_in_critical_ttc: w.cut_in_critical_ttc,
            cut_in_warning_time: w.cut_in_warning_time,
            cut_in_caution_time: w.cut_in_caution_time,
            raise_cycles: w.raise_cycles,
            release_cycles: w.release_cycles,
            min_hold_time: w.min_hold_time,
            ..WarnConfig::DEFAULT
        }
    }

    /// The core's view of the ego vehicle.
    pub fn vehicle_params(&self) -> VehicleParams {
        let v = &self.vehicle;
        VehicleParams {
            wheelbase: v.wheelbase,
            mass: v.mass,
            class: v.class.into(),
            length: v.length,
            width: v.width,
            front_overhang_from_rear_axle: v.front_overhang_from_rear_axle,
        }
    }
}

fn range(
    field: &'static str,
    value: f32,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Result<(), ConfigError> {
    let v = f64::from(value);
    // `!(a <= b)` rather than `a > b` so NaN is rejected too.
    if !(v >= min && v <= max) {
        return Err(ConfigError::OutOfRange {
            field,
            value: v,
            min,
            max,
            unit,
        });
    }
    Ok(())
}

fn range_u(
    field: &'static str,
    value: u32,
    min: u32,
    max: u32,
    unit: &'static str,
) -> Result<(), ConfigError> {
    if value < min || value > max {
        return Err(ConfigError::OutOfRange {
            field,
            value: f64::from(value),
            min: f64::from(min),
            max: f64::from(max),
            unit,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_default_file_equals_the_built_in_defaults() {
        let text = include_str!("../../fixtures/vehicles/default.toml");
        let cfg = VehicleConfig::parse(text, "default.toml").unwrap();
        assert_eq!(cfg, VehicleConfig::default());
    }

    #[test]
    fn out_of_range_names_field_and_range() {
        let err = VehicleConfig::parse("[vehicle]\nwheelbase = 9.5\n", "x.toml").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("vehicle.wheelbase"), "{msg}");
        assert!(msg.contains("1..=8"), "{msg}");
    }

    #[test]
    fn nan_and_unknown_fields_are_rejected() {
        let err = VehicleConfig::parse("[vehicle]\nmass = nan\n", "x.toml").unwrap_err();
        assert!(err.to_string().contains("vehicle.mass"), "{err}");
        let err = VehicleConfig::parse("[vehicle]\nwheelbsae = 2.0\n", "x.toml").unwrap_err();
        assert!(err.to_string().contains("wheelbsae"), "{err}");
    }

    #[test]
    fn contradicting_thresholds_are_rejected() {
        let text = "[warning]\nfcw_caution_decel = 4.0\nfcw_warning_decel = 3.0\n";
        let err = VehicleConfig::parse(text, "x.toml").unwrap_err();
        assert!(err.to_string().contains("fcw_caution_decel"), "{err}");
    }

    #[test]
    fn defaults_reproduce_the_core_warn_config() {
        let w = VehicleConfig::default().warn_config();
        let d = WarnConfig::DEFAULT;
        assert!((w.min_speed - d.min_speed).abs() < 1e-6);
        assert!((w.max_speed - d.max_speed).abs() < 1e-5);
        assert!((w.input_timeout - d.input_timeout).abs() < 1e-6);
        assert_eq!(
            (w.raise_cycles, w.fcw_warning_decel),
            (d.raise_cycles, d.fcw_warning_decel)
        );
    }

    #[test]
    fn sensor_id_range_is_checked() {
        let err = VehicleConfig::parse("[radar]\nsensor_id = 8\n", "x.toml").unwrap_err();
        assert!(err.to_string().contains("radar.sensor_id"), "{err}");
    }
}
