//! 0x301 YawRateInformation: ego yaw rate.

use super::{MessageSpec, Signal};

/// RadarDevice_YawRate, deg/s, positive turning left.
pub const YAW_RATE: Signal = Signal::motorola("RadarDevice_YawRate", 7, 16, 0.01, -327.68, "deg/s");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "YawRateInformation",
    id: 0x301,
    shifts_with_sensor_id: true,
    dlc: 2,
    signals: &[YAW_RATE],
};

packet_view!(SPEC);
raw_fields! {
    /// RadarDevice_YawRate raw.
    yaw_rate / set_yaw_rate: u16 = YAW_RATE;
}

/// YawRateInformation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Yaw rate, rad/s, positive turning left (the wire carries deg/s).
    pub yaw_rate: f32,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            yaw_rate: YAW_RATE.physical(p.yaw_rate().into()).to_radians(),
        }
    }

    /// Writes into a packet; the rate saturates at ±327.68 deg/s.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_raw(&YAW_RATE, YAW_RATE.raw_of(self.yaw_rate.to_degrees()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_is_mid_range() {
        let bytes = 32768u16.to_be_bytes();
        let r = Repr::parse(&Packet::new_checked(&bytes[..]).unwrap());
        assert!(r.yaw_rate.abs() < 1e-6);
        let left = Repr {
            yaw_rate: 10f32.to_radians(),
        };
        let mut out = [0u8; 2];
        left.emit(&mut Packet::new_unchecked(&mut out[..]));
        assert_eq!(u16::from_be_bytes(out), 32768 + 1000);
    }
}
