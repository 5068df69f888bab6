//! 0x60C Obj_2_Quality: standard deviations, measurement state and probability of existence of
//! one object.

use super::{MessageSpec, Signal};

/// Obj_ID.
pub const OBJ_ID: Signal = Signal::motorola("Obj_ID", 7, 8, 1.0, 0.0, "");
/// Obj_DistLong_rms (index into the radar's rms table).
pub const DIST_LONG_RMS: Signal = Signal::motorola("Obj_DistLong_rms", 15, 5, 1.0, 0.0, "");
/// Obj_DistLat_rms.
pub const DIST_LAT_RMS: Signal = Signal::motorola("Obj_DistLat_rms", 10, 5, 1.0, 0.0, "");
/// Obj_VrelLong_rms.
pub const VREL_LONG_RMS: Signal = Signal::motorola("Obj_VrelLong_rms", 21, 5, 1.0, 0.0, "");
/// Obj_VrelLat_rms.
pub const VREL_LAT_RMS: Signal = Signal::motorola("Obj_VrelLat_rms", 16, 5, 1.0, 0.0, "");
/// Obj_ArelLong_rms.
pub const AREL_LONG_RMS: Signal = Signal::motorola("Obj_ArelLong_rms", 27, 5, 1.0, 0.0, "");
/// Obj_ArelLat_rms.
pub const AREL_LAT_RMS: Signal = Signal::motorola("Obj_ArelLat_rms", 38, 5, 1.0, 0.0, "");
/// Obj_Orientation_rms.
pub const ORIENTATION_RMS: Signal = Signal::motorola("Obj_Orientation_rms", 33, 5, 1.0, 0.0, "");
/// Obj_MeasState.
pub const MEAS_STATE: Signal = Signal::motorola("Obj_MeasState", 52, 3, 1.0, 0.0, "");
/// Obj_ProbOfExist.
pub const PROB_OF_EXIST: Signal = Signal::motorola("Obj_ProbOfExist", 55, 3, 1.0, 0.0, "");

/// The message.
pub const SPEC: MessageSpec = MessageSpec {
    name: "Obj_2_Quality",
    id: 0x60C,
    shifts_with_sensor_id: true,
    dlc: 7,
    signals: &[
        OBJ_ID,
        DIST_LONG_RMS,
        DIST_LAT_RMS,
        VREL_LONG_RMS,
        VREL_LAT_RMS,
        AREL_LONG_RMS,
        AREL_LAT_RMS,
        ORIENTATION_RMS,
        MEAS_STATE,
        PROB_OF_EXIST,
    ],
};

packet_view!(SPEC);
raw_fields! {
    /// Obj_ID raw.
    obj_id / set_obj_id: u8 = OBJ_ID;
    /// Obj_DistLong_rms raw.
    dist_long_rms / set_dist_long_rms: u8 = DIST_LONG_RMS;
    /// Obj_DistLat_rms raw.
    dist_lat_rms / set_dist_lat_rms: u8 = DIST_LAT_RMS;
    /// Obj_VrelLong_rms raw.
    vrel_long_rms / set_vrel_long_rms: u8 = VREL_LONG_RMS;
    /// Obj_VrelLat_rms raw.
    vrel_lat_rms / set_vrel_lat_rms: u8 = VREL_LAT_RMS;
    /// Obj_ArelLong_rms raw.
    arel_long_rms / set_arel_long_rms: u8 = AREL_LONG_RMS;
    /// Obj_ArelLat_rms raw.
    arel_lat_rms / set_arel_lat_rms: u8 = AREL_LAT_RMS;
    /// Obj_Orientation_rms raw.
    orientation_rms / set_orientation_rms: u8 = ORIENTATION_RMS;
    /// Obj_MeasState raw.
    meas_state / set_meas_state: u8 = MEAS_STATE;
    /// Obj_ProbOfExist raw.
    prob_of_exist / set_prob_of_exist: u8 = PROB_OF_EXIST;
}

enum_with_unknown! {
    /// Obj_MeasState. Raw 6 and 7 are undefined.
    pub enum MeasState(u8) {
        /// Deleted.
        Deleted = 0,
        /// New.
        New = 1,
        /// Measured.
        Measured = 2,
        /// Predicted.
        Predicted = 3,
        /// Deleted for merge.
        DeletedForMerge = 4,
        /// New from merge.
        NewFromMerge = 5,
    }
}

enum_with_unknown! {
    /// Obj_ProbOfExist bins. All eight 3-bit values are defined (0 is "invalid").
    pub enum ProbOfExist(u8) {
        /// The radar has no estimate.
        Invalid = 0,
        /// Below 25 %.
        Below25 = 1,
        /// 25 % up to 50 %.
        Below50 = 2,
        /// 50 % up to 75 %.
        Below75 = 3,
        /// 75 % up to 90 %.
        Below90 = 4,
        /// 90 % up to 99 %.
        Below99 = 5,
        /// 99 % up to 99.9 %.
        Below999 = 6,
        /// 99.9 % up to 100 %.
        UpTo100 = 7,
    }
}

impl ProbOfExist {
    /// The lower edge of the bin, 0…1, as the core's `prob_exist`. The lower edge, not the
    /// centre, so an object is never taken as more certain than the radar says. `None` for
    /// `Invalid` and unknown raw values: there is no estimate to pass on.
    pub fn lower_edge(self) -> Option<f32> {
        match self {
            ProbOfExist::Below25 => Some(0.0),
            ProbOfExist::Below50 => Some(0.25),
            ProbOfExist::Below75 => Some(0.5),
            ProbOfExist::Below90 => Some(0.75),
            ProbOfExist::Below99 => Some(0.9),
            ProbOfExist::Below999 => Some(0.99),
            ProbOfExist::UpTo100 => Some(0.999),
            ProbOfExist::Invalid | ProbOfExist::Unknown(_) => None,
        }
    }
}

/// Obj_2_Quality. The rms fields stay raw indices: the radar's rms table is not part of the
/// project's protocol sheet, and the core does not use them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Repr {
    /// Object ID.
    pub id: u8,
    /// rms indices: DistLong, DistLat, VrelLong, VrelLat, ArelLong, ArelLat, Orientation.
    pub rms: [u8; 7],
    /// Measurement state.
    pub meas_state: MeasState,
    /// Probability of existence.
    pub prob_of_exist: ProbOfExist,
}

impl Repr {
    /// Parses a checked packet.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Repr {
        Repr {
            id: p.obj_id(),
            rms: [
                p.dist_long_rms(),
                p.dist_lat_rms(),
                p.vrel_long_rms(),
                p.vrel_lat_rms(),
                p.arel_long_rms(),
                p.arel_lat_rms(),
                p.orientation_rms(),
            ],
            meas_state: MeasState::from(p.meas_state()),
            prob_of_exist: ProbOfExist::from(p.prob_of_exist()),
        }
    }

    /// Writes into a packet (raw values saturate at their width).
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>) {
        p.set_obj_id(self.id);
        p.set_dist_long_rms(self.rms[0]);
        p.set_dist_lat_rms(self.rms[1]);
        p.set_vrel_long_rms(self.rms[2]);
        p.set_vrel_lat_rms(self.rms[3]);
        p.set_arel_long_rms(self.rms[4]);
        p.set_arel_lat_rms(self.rms[5]);
        p.set_orientation_rms(self.rms[6]);
        p.set_meas_state(self.meas_state.into());
        p.set_prob_of_exist(self.prob_of_exist.into());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_bins() {
        let r = Repr {
            id: 42,
            rms: [1, 2, 3, 4, 5, 6, 31],
            meas_state: MeasState::Measured,
            prob_of_exist: ProbOfExist::Below99,
        };
        let mut buf = [0u8; 7];
        r.emit(&mut Packet::new_unchecked(&mut buf[..]));
        assert_eq!(Repr::parse(&Packet::new_checked(&buf[..]).unwrap()), r);
        assert_eq!(ProbOfExist::from(0).lower_edge(), None);
        assert_eq!(ProbOfExist::from(1).lower_edge(), Some(0.0));
        assert_eq!(ProbOfExist::from(7).lower_edge(), Some(0.999));
        assert_eq!(MeasState::from(6), MeasState::Unknown(6));
    }
}
