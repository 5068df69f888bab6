//! 0x60A Obj_0_Status: starts every measurement cycle.

use super::{MessageSpec, Signal};

/// Obj_NofObjects.
pub const NOF_OBJECTS: Signal = Signal::motorola("Obj_NofObjects", 7, 8, 1.0, 0.0, "");
/// Obj_MeasCounter.
pub const MEAS_COUNTER: Signal = Signal::motorola("Obj_MeasCounter", 15, 16, 1.0, 0.0, "");
/// Obj_InterfaceVersion.
pub const INTERFACE_VERSION: Signal = Signal::motorola("Obj_InterfaceVersion", 31, 4, 1.0, 0.0, "");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "Obj_0_Status",
    id: 0x60A,
    shifts_with_sensor_id: true,
    dlc: 4,
    signals: &[NOF_OBJECTS, MEAS_COUNTER, INTERFACE_VERSION],
};

packet_view!(SPEC);
raw_fields! {
    /// Obj_NofObjects raw.
    nof_objects / set_nof_objects: u8 = NOF_OBJECTS;
    /// Obj_MeasCounter raw.
    meas_counter / set_meas_counter: u16 = MEAS_COUNTER;
    /// Obj_InterfaceVersion raw.
    interface_version / set_interface_version: u8 = INTERFACE_VERSION;
}

/// Obj_0_Status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Objects announced for this cycle.
    pub nof_objects: u8,
    /// Measurement counter (wraps at 65535).
    pub meas_counter: u16,
    /// Interface version.
    pub interface_version: u8,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            nof_objects: p.nof_objects(),
            meas_counter: p.meas_counter(),
            interface_version: p.interface_version(),
        }
    }

    /// Writes into a packet (the interface version saturates at 15).
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_nof_objects(self.nof_objects);
        p.set_meas_counter(self.meas_counter);
        p.set_interface_version(self.interface_version);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BYTES: [u8; 4] = [0x0C, 0x12, 0x34, 0x10];

    #[test]
    fn ars408_vector() {
        let r = Repr::parse(&Packet::new_checked(&BYTES[..]).unwrap());
        assert_eq!(
            r,
            Repr {
                nof_objects: 12,
                meas_counter: 0x1234,
                interface_version: 1
            }
        );
        let mut out = [0u8; 4];
        r.emit(&mut Packet::new_unchecked(&mut out[..]));
        assert_eq!(out, BYTES);
    }
}
