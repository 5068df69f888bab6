//! The vehicle, assembler and warning configuration, built the way the host builds them from
//! `fixtures/vehicles/default.toml` (`edrf_host::config::VehicleConfig::{vehicle_params,
//! warn_config}` and `edrf_host::pipeline::assembler_config`), so the firmware and
//! `edrf replay` judge a fixture identically. build.rs turns the file into constants; the
//! mapping below restates the host's, operation for operation, because the host crate needs
//! std. `fw-compare` fails on any difference that changes a decision or F.

use edrf_can::assemble::{AssemblerConfig, Mounting};
use edrf_core::{ObjectClass, VehicleParams, WarnConfig};

#[allow(dead_code)]
mod file {
    include!(concat!(env!("OUT_DIR"), "/vehicle_file.rs"));
}

/// The host's classes (`ClassName`); any other name is refused when the host loads the file,
/// so the firmware refuses it too.
const fn class(name: &str) -> ObjectClass {
    match name.as_bytes() {
        b"car" => ObjectClass::Car,
        b"truck" => ObjectClass::Truck,
        b"motorcycle" => ObjectClass::Motorcycle,
        _ => panic!("vehicle.class must be car, truck or motorcycle"),
    }
}

/// `[vehicle]`.
pub fn vehicle() -> VehicleParams {
    VehicleParams {
        wheelbase: file::VEHICLE_WHEELBASE,
        mass: file::VEHICLE_MASS,
        class: const { class(file::VEHICLE_CLASS) },
        length: file::VEHICLE_LENGTH,
        width: file::VEHICLE_WIDTH,
        front_overhang_from_rear_axle: file::VEHICLE_FRONT_OVERHANG_FROM_REAR_AXLE,
    }
}

/// `[radar]` and `[timeouts].cycle_ms`.
pub fn assembler() -> AssemblerConfig {
    AssemblerConfig {
        sensor_id: file::RADAR_SENSOR_ID as u8,
        cycle_timeout_us: file::TIMEOUTS_CYCLE_MS as u64 * 1000,
        mounting: Mounting {
            x: file::RADAR_MOUNT_X,
            y: file::RADAR_MOUNT_Y,
            yaw: file::RADAR_MOUNT_YAW_DEG.to_radians(),
        },
        ..AssemblerConfig::default()
    }
}

/// `[warning]` and `[timeouts].ego_ms`.
pub fn warn() -> WarnConfig {
    WarnConfig {
        min_speed: file::WARNING_MIN_SPEED_KMH / 3.6,
        max_speed: file::WARNING_MAX_SPEED_KMH / 3.6,
        input_timeout: file::TIMEOUTS_EGO_MS as u32 as f32 / 1000.0,
        min_prob_exist: file::WARNING_MIN_PROB_EXIST,
        corridor_margin: file::WARNING_CORRIDOR_MARGIN,
        reaction_time: file::WARNING_REACTION_TIME,
        fcw_warning_decel: file::WARNING_FCW_WARNING_DECEL,
        fcw_caution_decel: file::WARNING_FCW_CAUTION_DECEL,
        cut_in_critical_ttc: file::WARNING_CUT_IN_CRITICAL_TTC,
        cut_in_warning_time: file::WARNING_CUT_IN_WARNING_TIME,
        cut_in_caution_time: file::WARNING_CUT_IN_CAUTION_TIME,
        raise_cycles: file::WARNING_RAISE_CYCLES as u8,
        release_cycles: file::WARNING_RELEASE_CYCLES as u8,
        min_hold_time: file::WARNING_MIN_HOLD_TIME,
        ..WarnConfig::DEFAULT
    }
}

/// `[timeouts].object_list_ms`, µs: the host pipeline's watchdog period.
pub fn watchdog_us() -> u64 {
    file::TIMEOUTS_OBJECT_LIST_MS as u64 * 1000
}
