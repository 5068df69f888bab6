//! 0x60D Obj_3_Extended: relative acceleration, class, orientation and size of one object.

use super::{MessageSpec, Signal};

/// Obj_ID.
pub const OBJ_ID: Signal = Signal::motorola("Obj_ID", 7, 8, 1.0, 0.0, "");
/// Obj_ArelLong, m/s².
pub const AREL_LONG: Signal = Signal::motorola("Obj_ArelLong", 15, 11, 0.01, -10.0, "m/s^2");
/// Obj_ArelLat, m/s².
pub const AREL_LAT: Signal = Signal::motorola("Obj_ArelLat", 20, 9, 0.01, -2.5, "m/s^2");
/// Obj_Class.
pub const CLASS: Signal = Signal::motorola("Obj_Class", 26, 3, 1.0, 0.0, "");
/// Obj_OrientationAngle, degrees.
pub const ORIENTATION: Signal =
    Signal::motorola("Obj_OrientationAngle", 39, 10, 0.4, -180.0, "deg");
/// Obj_Length, m.
pub const LENGTH: Signal = Signal::motorola("Obj_Length", 55, 8, 0.2, 0.0, "m");
/// Obj_Width, m.
pub const WIDTH: Signal = Signal::motorola("Obj_Width", 63, 8, 0.2, 0.0, "m");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "Obj_3_Extended",
    id: 0x60D,
    shifts_with_sensor_id: true,
    dlc: 8,
    signals: &[
        OBJ_ID,
        AREL_LONG,
        AREL_LAT,
        CLASS,
        ORIENTATION,
        LENGTH,
        WIDTH,
    ],
};

packet_view!(SPEC);
raw_fields! {
    /// Obj_ID raw.
    obj_id / set_obj_id: u8 = OBJ_ID;
    /// Obj_ArelLong raw.
    arel_long / set_arel_long: u16 = AREL_LONG;
    /// Obj_ArelLat raw.
    arel_lat / set_arel_lat: u16 = AREL_LAT;
    /// Obj_Class raw.
    class / set_class: u8 = CLASS;
    /// Obj_OrientationAngle raw.
    orientation / set_orientation: u16 = ORIENTATION;
    /// Obj_Length raw.
    length / set_length: u8 = LENGTH;
    /// Obj_Width raw.
    width / set_width: u8 = WIDTH;
}

enum_with_unknown! {
    /// Obj_Class. Raw 7 is reserved by the radar and parses as `Unknown(7)`.
    pub enum ClassRaw(u8) {
        /// Point target.
        Point = 0,
        /// Car.
        Car = 1,
        /// Truck.
        Truck = 2,
        /// Pedestrian.
        Pedestrian = 3,
        /// Motorcycle.
        Motorcycle = 4,
        /// Bicycle.
        Bicycle = 5,
        /// Wide target (guard rail, bridge).
        Wide = 6,
    }
}

impl ClassRaw {
    /// The core's class. `Point` and `Wide` carry no road-user type, and the reserved value
    /// carries nothing, so all three become [`edrf_core::ObjectClass::Unknown`]; the
    /// assembler counts the reserved value as flagged.
    pub fn to_core(self) -> edrf_core::ObjectClass {
        use edrf_core::ObjectClass as C;
        match self {
            ClassRaw::Car => C::Car,
            ClassRaw::Truck => C::Truck,
            ClassRaw::Pedestrian => C::Pedestrian,
            ClassRaw::Motorcycle => C::Motorcycle,
            ClassRaw::Bicycle => C::Bicycle,
            ClassRaw::Point | ClassRaw::Wide | ClassRaw::Unknown(_) => C::Unknown,
        }
    }
}

/// Obj_3_Extended in SI units, sensor frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Object ID.
    pub id: u8,
    /// Relative longitudinal acceleration, m/s².
    pub arel_long: f32,
    /// Relative lateral acceleration, m/s².
    pub arel_lat: f32,
    /// Class.
    pub class: ClassRaw,
    /// Orientation relative to the sensor x axis, rad (the wire carries degrees).
    pub orientation: f32,
    /// Length, m.
    pub length: f32,
    /// Width, m.
    pub width: f32,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            id: p.obj_id(),
            arel_long: AREL_LONG.physical(p.arel_long().into()),
            arel_lat: AREL_LAT.physical(p.arel_lat().into()),
            class: ClassRaw::from(p.class()),
            orientation: ORIENTATION.physical(p.orientation().into()).to_radians(),
            length: LENGTH.physical(p.length().into()),
            width: WIDTH.physical(p.width().into()),
        }
    }

    /// Writes into a packet. Physical values outside a signal's range saturate.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_obj_id(self.id);
        p.set_raw(&AREL_LONG, AREL_LONG.raw_of(self.arel_long));
        p.set_raw(&AREL_LAT, AREL_LAT.raw_of(self.arel_lat));
        p.set_raw(&CLASS, u8::from(self.class).into());
        p.set_raw(
            &ORIENTATION,
            ORIENTATION.raw_of(self.orientation.to_degrees()),
        );
        p.set_raw(&LENGTH, LENGTH.raw_of(self.length));
        p.set_raw(&WIDTH, WIDTH.raw_of(self.width));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BYTES: [u8; 8] = [0x07, 0x6A, 0x51, 0x81, 0x71, 0xC0, 0x17, 0x09];

    #[test]
    fn ars408_vector() {
        let r = Repr::parse(&Packet::new_checked(&BYTES[..]).unwrap());
        assert_eq!(r.id, 7);
        assert!((r.arel_long - -1.5).abs() < 1e-4);
        assert!((r.arel_lat - 0.3).abs() < 1e-4);
        assert_eq!(r.class, ClassRaw::Car);
        assert!((r.orientation.to_degrees() - 2.0).abs() < 1e-3);
        assert!((r.length - 4.6).abs() < 1e-4);
        assert!((r.width - 1.8).abs() < 1e-4);
        let mut out = [0u8; 8];
        r.emit(&mut Packet::new_unchecked(&mut out[..]));
        assert_eq!(out, BYTES);
    }

    #[test]
    fn reserved_class_is_unknown_raw() {
        assert_eq!(ClassRaw::from(7), ClassRaw::Unknown(7));
        assert_eq!(u8::from(ClassRaw::Unknown(7)), 7);
        assert_eq!(ClassRaw::Wide.to_core(), edrf_core::ObjectClass::Unknown);
    }
}
