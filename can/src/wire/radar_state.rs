//! 0x201 RadarState: the radar's configuration and fault flags (about 1 Hz).

use super::{MessageSpec, Signal};

/// RadarState_MaxDistanceCfg, m.
pub const MAX_DISTANCE_CFG: Signal =
    Signal::motorola("RadarState_MaxDistanceCfg", 15, 10, 2.0, 0.0, "m");
/// RadarState_Persistent_Error.
pub const PERSISTENT_ERROR: Signal =
    Signal::motorola("RadarState_Persistent_Error", 21, 1, 1.0, 0.0, "");
/// RadarState_Interference.
pub const INTERFERENCE: Signal = Signal::motorola("RadarState_Interference", 20, 1, 1.0, 0.0, "");
/// RadarState_Temperature_Error.
pub const TEMPERATURE_ERROR: Signal =
    Signal::motorola("RadarState_Temperature_Error", 19, 1, 1.0, 0.0, "");
/// RadarState_Temporary_Error.
pub const TEMPORARY_ERROR: Signal =
    Signal::motorola("RadarState_Temporary_Error", 18, 1, 1.0, 0.0, "");
/// RadarState_Voltage_Error.
pub const VOLTAGE_ERROR: Signal = Signal::motorola("RadarState_Voltage_Error", 17, 1, 1.0, 0.0, "");
/// RadarState_SensorID.
pub const SENSOR_ID: Signal = Signal::motorola("RadarState_SensorID", 34, 3, 1.0, 0.0, "");
/// RadarState_OutputTypeCfg.
pub const OUTPUT_TYPE_CFG: Signal =
    Signal::motorola("RadarState_OutputTypeCfg", 43, 2, 1.0, 0.0, "");
/// RadarState_SendQualityCfg.
pub const SEND_QUALITY_CFG: Signal =
    Signal::motorola("RadarState_SendQualityCfg", 44, 1, 1.0, 0.0, "");
/// RadarState_SendExtInfoCfg.
pub const SEND_EXT_INFO_CFG: Signal =
    Signal::motorola("RadarState_SendExtInfoCfg", 45, 1, 1.0, 0.0, "");
/// RadarState_MotionRxState.
pub const MOTION_RX_STATE: Signal =
    Signal::motorola("RadarState_MotionRxState", 47, 2, 1.0, 0.0, "");

/// The message (only the signals the project uses; the rest of the frame is ignored).
pub const SPEC: MessageSpec = MessageSpec {
    name: "RadarState",
    id: 0x201,
    shifts_with_sensor_id: true,
    dlc: 8,
    signals: &[
        MAX_DISTANCE_CFG,
        PERSISTENT_ERROR,
        INTERFERENCE,
        TEMPERATURE_ERROR,
        TEMPORARY_ERROR,
        VOLTAGE_ERROR,
        SENSOR_ID,
        OUTPUT_TYPE_CFG,
        SEND_QUALITY_CFG,
        SEND_EXT_INFO_CFG,
        MOTION_RX_STATE,
    ],
};

packet_view!(SPEC);
raw_fields! {
    /// RadarState_MaxDistanceCfg raw.
    max_distance_cfg / set_max_distance_cfg: u16 = MAX_DISTANCE_CFG;
    /// RadarState_Persistent_Error raw.
    persistent_error / set_persistent_error: u8 = PERSISTENT_ERROR;
    /// RadarState_Interference raw.
    interference / set_interference: u8 = INTERFERENCE;
    /// RadarState_Temperature_Error raw.
    temperature_error / set_temperature_error: u8 = TEMPERATURE_ERROR;
    /// RadarState_Temporary_Error raw.
    temporary_error / set_temporary_error: u8 = TEMPORARY_ERROR;
    /// RadarState_Voltage_Error raw.
    voltage_error / set_voltage_error: u8 = VOLTAGE_ERROR;
    /// RadarState_SensorID raw.
    sensor_id / set_sensor_id: u8 = SENSOR_ID;
    /// RadarState_OutputTypeCfg raw.
    output_type_cfg / set_output_type_cfg: u8 = OUTPUT_TYPE_CFG;
    /// RadarState_SendQualityCfg raw.
    send_quality_cfg / set_send_quality_cfg: u8 = SEND_QUALITY_CFG;
    /// RadarState_SendExtInfoCfg raw.
    send_ext_info_cfg / set_send_ext_info_cfg: u8 = SEND_EXT_INFO_CFG;
    /// RadarState_MotionRxState raw.
    motion_rx_state / set_motion_rx_state: u8 = MOTION_RX_STATE;
}

enum_with_unknown! {
    /// RadarState_OutputTypeCfg. Raw 3 is undefined.
    pub enum OutputType(u8) {
        /// No output.
        None = 0,
        /// Objects.
        Objects = 1,
        /// Clusters.
        Clusters = 2,
    }
}

enum_with_unknown! {
    /// RadarState_MotionRxState: which ego-motion inputs the radar misses.
    pub enum MotionRxState(u8) {
        /// Both received.
        Ok = 0,
        /// Speed missing.
        SpeedMissing = 1,
        /// Yaw rate missing.
        YawRateMissing = 2,
        /// Both missing.
        BothMissing = 3,
    }
}

/// RadarState.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Configured maximum distance, m.
    pub max_distance: f32,
    /// Persistent error.
    pub persistent_error: bool,
    /// Interference detected.
    pub interference: bool,
    /// Temperature error.
    pub temperature_error: bool,
    /// Temporary error.
    pub temporary_error: bool,
    /// Voltage error.
    pub voltage_error: bool,
    /// Sensor ID, 0..=7.
    pub sensor_id: u8,
    /// Output type.
    pub output_type: OutputType,
    /// 0x60C quality frames are sent.
    pub send_quality: bool,
    /// 0x60D extended frames are sent.
    pub send_ext_info: bool,
    /// Ego-motion reception state.
    pub motion_rx_state: MotionRxState,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            max_distance: MAX_DISTANCE_CFG.physical(p.max_distance_cfg().into()),
            persistent_error: p.persistent_error() != 0,
            interference: p.interference() != 0,
            temperature_error: p.temperature_error() != 0,
            temporary_error: p.temporary_error() != 0,
            voltage_error: p.voltage_error() != 0,
            sensor_id: p.sensor_id(),
            output_type: OutputType::from(p.output_type_cfg()),
            send_quality: p.send_quality_cfg() != 0,
            send_ext_info: p.send_ext_info_cfg() != 0,
            motion_rx_state: MotionRxState::from(p.motion_rx_state()),
        }
    }

    /// Writes into a packet.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_raw(
            &MAX_DISTANCE_CFG,
            MAX_DISTANCE_CFG.raw_of(self.max_distance),
        );
        p.set_persistent_error(self.persistent_error.into());
        p.set_interference(self.interference.into());
        p.set_temperature_error(self.temperature_error.into());
        p.set_temporary_error(self.temporary_error.into());
        p.set_voltage_error(self.voltage_error.into());
        p.set_sensor_id(self.sensor_id);
        p.set_output_type_cfg(self.output_type.into());
        p.set_send_quality_cfg(self.send_quality.into());
        p.set_send_ext_info_cfg(self.send_ext_info.into());
        p.set_motion_rx_state(self.motion_rx_state.into());
    }

    /// Any of the radar's fault flags is set.
    pub fn any_fault(&self) -> bool {
        self.persistent_error
            || self.temperature_error
            || self.temporary_error
            || self.voltage_error
            || self.interference
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let r = Repr {
            max_distance: 196.0,
            persistent_error: false,
            interference: true,
            temperature_error: false,
            temporary_error: true,
            voltage_error: false,
            sensor_id: 3,
            output_type: OutputType::Objects,
            send_quality: true,
            send_ext_info: true,
            motion_rx_state: MotionRxState::YawRateMissing,
        };
        let mut buf = [0u8; 8];
        r.emit(&mut Packet::new_unchecked(&mut buf[..]));
        let p = Packet::new_checked(&buf[..]).unwrap();
        assert_eq!(p.max_distance_cfg(), 98);
        assert_eq!(Repr::parse(&p), r);
    }
}
