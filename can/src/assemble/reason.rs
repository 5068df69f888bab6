//! Why a cycle produced no snapshot, or why frames were discarded.

/// The three per-object frame kinds of a cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ObjectFrame {
    /// 0x60B Obj_1_General.
    General,
    /// 0x60C Obj_2_Quality.
    Quality,
    /// 0x60D Obj_3_Extended.
    Extended,
}

/// Frames of each kind in a cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrameTally {
    /// General frames.
    pub general: u8,
    /// Quality frames.
    pub quality: u8,
    /// Extended frames.
    pub extended: u8,
}

/// Why a cycle produced no snapshot ([`super::Event::Dropped`]) or why frames were thrown
/// away after their cycle had been reported ([`super::Event::Stray`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DropReason {
    /// The cycle ended (the next 0x60A arrived, or the timeout passed) before all announced
    /// frames arrived.
    MissingFrames {
        /// The cycle's MeasCounter.
        meas_counter: u16,
        /// Frames announced (NofObjects of each expected kind).
        expected: FrameTally,
        /// Frames received.
        received: FrameTally,
        /// Ended by the cycle timeout rather than by the next cycle.
        timed_out: bool,
    },
    /// More frames of a kind than NofObjects, or quality/extended frames when the radar is
    /// not configured to send them. As a [`super::Event::Stray`]: object frames after the
    /// cycle was already complete and emitted.
    ExtraFrames {
        /// The cycle's MeasCounter.
        meas_counter: u16,
        /// The kind of the first extra frame.
        kind: ObjectFrame,
    },
    /// Two frames of one kind for the same object ID.
    DuplicateObject {
        /// The cycle's MeasCounter.
        meas_counter: u16,
        /// Object ID.
        id: u8,
        /// Frame kind.
        kind: ObjectFrame,
    },
    /// A quality or extended frame for an object without a general frame in this cycle.
    UnknownObject {
        /// The cycle's MeasCounter.
        meas_counter: u16,
        /// Object ID.
        id: u8,
        /// Frame kind.
        kind: ObjectFrame,
    },
    /// The MeasCounter did not advance by one: whole cycles were lost (or one repeated).
    MeasCounterJump {
        /// The counter expected.
        expected: u16,
        /// The counter received.
        got: u16,
    },
    /// Object frames of a cycle that had already timed out (as [`super::Event::Stray`]).
    LateFrames {
        /// The timed-out cycle's MeasCounter.
        meas_counter: u16,
        /// The kind of the first late frame.
        kind: ObjectFrame,
    },
    /// NofObjects exceeds what the ARS408 can send (and what the staging buffer holds).
    TooManyObjects {
        /// The cycle's MeasCounter.
        meas_counter: u16,
        /// NofObjects announced.
        announced: u8,
    },
}

impl core::fmt::Display for DropReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DropReason::MissingFrames {
                meas_counter,
                expected,
                received,
                timed_out,
            } => write!(
                f,
                "cycle {meas_counter}: missing frames (general {}/{}, quality {}/{}, extended {}/{}){}",
                received.general,
                expected.general,
                received.quality,
                expected.quality,
                received.extended,
                expected.extended,
                if *timed_out { ", timed out" } else { "" }
            ),
            DropReason::ExtraFrames { meas_counter, kind } => {
                write!(f, "cycle {meas_counter}: extra {kind:?} frame")
            }
            DropReason::DuplicateObject {
                meas_counter,
                id,
                kind,
            } => write!(f, "cycle {meas_counter}: duplicate {kind:?} frame for object {id}"),
            DropReason::UnknownObject {
                meas_counter,
                id,
                kind,
            } => write!(f, "cycle {meas_counter}: {kind:?} frame for unknown object {id}"),
            DropReason::MeasCounterJump { expected, got } => {
                write!(f, "MeasCounter jump: expected {expected}, got {got}")
            }
            DropReason::LateFrames { meas_counter, kind } => {
                write!(f, "cycle {meas_counter}: {kind:?} frame after the cycle timed out")
            }
            DropReason::TooManyObjects {
                meas_counter,
                announced,
            } => write!(f, "cycle {meas_counter}: {announced} objects announced, at most 100"),
        }
    }
}
