//! 0x60B Obj_1_General: position, relative velocity, dynamic property and RCS of one object.

use super::{MessageSpec, Signal};

/// Obj_ID.
pub const OBJ_ID: Signal = Signal::motorola("Obj_ID", 7, 8, 1.0, 0.0, "");
/// Obj_DistLong, m.
pub const DIST_LONG: Signal = Signal::motorola("Obj_DistLong", 15, 13, 0.2, -500.0, "m");
/// Obj_DistLat, m.
pub const DIST_LAT: Signal = Signal::motorola("Obj_DistLat", 18, 11, 0.2, -204.6, "m");
/// Obj_VrelLong, m/s.
pub const VREL_LONG: Signal = Signal::motorola("Obj_VrelLong", 39, 10, 0.25, -128.0, "m/s");
/// Obj_VrelLat, m/s.
pub const VREL_LAT: Signal = Signal::motorola("Obj_VrelLat", 45, 9, 0.25, -64.0, "m/s");
/// Obj_DynProp.
pub const DYN_PROP: Signal = Signal::motorola("Obj_DynProp", 50, 3, 1.0, 0.0, "");
/// Obj_RCS, dBsm.
pub const RCS: Signal = Signal::motorola("Obj_RCS", 63, 8, 0.5, -64.0, "dBsm");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "Obj_1_General",
    id: 0x60B,
    shifts_with_sensor_id: true,
    dlc: 8,
    signals: &[
        OBJ_ID, DIST_LONG, DIST_LAT, VREL_LONG, VREL_LAT, DYN_PROP, RCS,
    ],
};

packet_view!(SPEC);
raw_fields! {
    /// Obj_ID raw.
    obj_id / set_obj_id: u8 = OBJ_ID;
    /// Obj_DistLong raw.
    dist_long / set_dist_long: u16 = DIST_LONG;
    /// Obj_DistLat raw.
    dist_lat / set_dist_lat: u16 = DIST_LAT;
    /// Obj_VrelLong raw.
    vrel_long / set_vrel_long: u16 = VREL_LONG;
    /// Obj_VrelLat raw.
    vrel_lat / set_vrel_lat: u16 = VREL_LAT;
    /// Obj_DynProp raw.
    dyn_prop / set_dyn_prop: u8 = DYN_PROP;
    /// Obj_RCS raw.
    rcs / set_rcs: u8 = RCS;
}

enum_with_unknown! {
    /// Obj_DynProp. All eight 3-bit values are defined; `Unknown` exists for symmetry with
    /// the other enumerations and is never produced by `parse`.
    pub enum DynPropRaw(u8) {
        /// Moving.
        Moving = 0,
        /// Stationary.
        Stationary = 1,
        /// Oncoming.
        Oncoming = 2,
        /// Stationary candidate.
        StationaryCandidate = 3,
        /// Unknown (the radar's own "unknown").
        RadarUnknown = 4,
        /// Crossing, stationary.
        CrossingStationary = 5,
        /// Crossing, moving.
        CrossingMoving = 6,
        /// Stopped.
        Stopped = 7,
    }
}

impl DynPropRaw {
    /// The core's dynamic property.
    pub fn to_core(self) -> edrf_core::DynProp {
        use edrf_core::DynProp as D;
        match self {
            DynPropRaw::Moving => D::Moving,
            DynPropRaw::Stationary => D::Stationary,
            DynPropRaw::Oncoming => D::Oncoming,
            DynPropRaw::StationaryCandidate => D::StationaryCandidate,
            DynPropRaw::RadarUnknown | DynPropRaw::Unknown(_) => D::Unknown,
            DynPropRaw::CrossingStationary => D::CrossingStationary,
            DynPropRaw::CrossingMoving => D::CrossingMoving,
            DynPropRaw::Stopped => D::Stopped,
        }
    }
}

/// Obj_1_General in SI units, sensor frame (x forward, y left, origin at the radar).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Object ID.
    pub id: u8,
    /// Longitudinal distance, m.
    pub dist_long: f32,
    /// Lateral distance, m, left positive.
    pub dist_lat: f32,
    /// Relative longitudinal velocity, m/s.
    pub vrel_long: f32,
    /// Relative lateral velocity, m/s.
    pub vrel_lat: f32,
    /// Dynamic property.
    pub dyn_prop: DynPropRaw,
    /// Radar cross-section, dBsm.
    pub rcs: f32,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            id: p.obj_id(),
            dist_long: DIST_LONG.physical(p.dist_long().into()),
            dist_lat: DIST_LAT.physical(p.dist_lat().into()),
            vrel_long: VREL_LONG.physical(p.vrel_long().into()),
            vrel_lat: VREL_LAT.physical(p.vrel_lat().into()),
            dyn_prop: DynPropRaw::from(p.dyn_prop()),
            rcs: RCS.physical(p.rcs().into()),
        }
    }

    /// Writes into a packet. Physical values outside a signal's range saturate.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_obj_id(self.id);
        p.set_raw(&DIST_LONG, DIST_LONG.raw_of(self.dist_long));
        p.set_raw(&DIST_LAT, DIST_LAT.raw_of(self.dist_lat));
        p.set_raw(&VREL_LONG, VREL_LONG.raw_of(self.vrel_long));
        p.set_raw(&VREL_LAT, VREL_LAT.raw_of(self.vrel_lat));
        p.set_raw(&DYN_PROP, u8::from(self.dyn_prop).into());
        p.set_raw(&RCS, RCS.raw_of(self.rcs));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vector in `ars408.md`.
    const BYTES: [u8; 8] = [0x07, 0x52, 0xD3, 0xF9, 0x7A, 0xE0, 0x42, 0x89];

    #[test]
    fn ars408_vector_parses() {
        let r = Repr::parse(&Packet::new_checked(&BYTES[..]).unwrap());
        assert_eq!(r.id, 7);
        assert!((r.dist_long - 30.0).abs() < 1e-3);
        assert!((r.dist_lat - -1.2).abs() < 1e-3);
        assert!((r.vrel_long - -5.25).abs() < 1e-4);
        assert!((r.vrel_lat - 0.5).abs() < 1e-4);
        assert_eq!(r.dyn_prop, DynPropRaw::Oncoming);
        assert!((r.rcs - 4.5).abs() < 1e-4);
    }

    #[test]
    fn ars408_vector_emits_byte_for_byte() {
        let r = Repr::parse(&Packet::new_checked(&BYTES[..]).unwrap());
        let mut out = [0u8; 8];
        r.emit(&mut Packet::new_unchecked(&mut out[..]));
        assert_eq!(out, BYTES);
    }

    #[test]
    fn short_buffer_is_truncated() {
        assert_eq!(
            Packet::new_checked(&BYTES[..7]),
            Err(crate::wire::WireError::Truncated { needed: 8, got: 7 })
        );
    }
}
