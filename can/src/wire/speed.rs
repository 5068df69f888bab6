//! 0x300 SpeedInformation: ego speed and direction (the ECU sends it to the radar; the core
//! reads the same frame as its speed input).

use super::{MessageSpec, Signal};

/// RadarDevice_SpeedDirection.
pub const SPEED_DIRECTION: Signal =
    Signal::motorola("RadarDevice_SpeedDirection", 7, 2, 1.0, 0.0, "");
/// RadarDevice_Speed, m/s.
pub const SPEED: Signal = Signal::motorola("RadarDevice_Speed", 4, 13, 0.02, 0.0, "m/s");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "SpeedInformation",
    id: 0x300,
    shifts_with_sensor_id: true,
    dlc: 2,
    signals: &[SPEED_DIRECTION, SPEED],
};

packet_view!(SPEC);
raw_fields! {
    /// RadarDevice_SpeedDirection raw.
    speed_direction / set_speed_direction: u8 = SPEED_DIRECTION;
    /// RadarDevice_Speed raw.
    speed / set_speed: u16 = SPEED;
}

enum_with_unknown! {
    /// RadarDevice_SpeedDirection. Raw 3 is undefined.
    pub enum SpeedDirection(u8) {
        /// Standing still.
        Standstill = 0,
        /// Forward.
        Forward = 1,
        /// Backward.
        Backward = 2,
    }
}

impl SpeedDirection {
    /// The core's direction; `None` for an undefined raw value (the assembler flags it and
    /// keeps the previous direction).
    pub fn to_core(self) -> Option<edrf_core::Direction> {
        match self {
            SpeedDirection::Standstill => Some(edrf_core::Direction::Standstill),
            SpeedDirection::Forward => Some(edrf_core::Direction::Forward),
            SpeedDirection::Backward => Some(edrf_core::Direction::Backward),
            SpeedDirection::Unknown(_) => None,
        }
    }
}

/// SpeedInformation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Direction.
    pub direction: SpeedDirection,
    /// Speed over ground, m/s (0…163.82).
    pub speed: f32,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            direction: SpeedDirection::from(p.speed_direction()),
            speed: SPEED.physical(p.speed().into()),
        }
    }

    /// Writes into a packet; speed saturates at the signal's range.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_speed_direction(self.direction.into());
        p.set_raw(&SPEED, SPEED.raw_of(self.speed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_20_mps() {
        // Direction 1 in bits 7..6, speed raw 1000 in bits 4..0 of byte 0 and all of byte 1.
        let bytes = [0x40 | (1000u16 >> 8) as u8, (1000u16 & 0xFF) as u8];
        let r = Repr::parse(&Packet::new_checked(&bytes[..]).unwrap());
        assert_eq!(r.direction, SpeedDirection::Forward);
        assert!((r.speed - 20.0).abs() < 1e-4);
        let mut out = [0u8; 2];
        r.emit(&mut Packet::new_unchecked(&mut out[..]));
        assert_eq!(out, bytes);
    }
}
