//! Iterates the frame tables that build.rs embeds (layout documented there).

use edrf_can::CanFrame;
use embedded_can::{ExtendedId, Frame as _, Id, StandardId};

/// Bytes per record.
const RECORD: usize = 21;

/// One embedded frame: the `edrf-can` frame type the host's tests use too, with its log time.
pub struct Frame {
    /// Log time, µs since the Unix epoch.
    pub time_us: u64,
    /// The data frame.
    pub can: CanFrame,
}

/// The frames of one table, in log order. build.rs only writes well-formed records, so a
/// record that does not decode means the table is corrupt; it ends the iteration and is
/// counted in `corrupt` rather than skipped.
pub struct Frames<'a> {
    bytes: &'a [u8],
    /// Records that did not decode.
    pub corrupt: u32,
}

impl<'a> Frames<'a> {
    /// Frames of a table.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, corrupt: 0 }
    }
}

impl Iterator for Frames<'_> {
    type Item = Frame;
    fn next(&mut self) -> Option<Frame> {
        if self.bytes.is_empty() {
            return None;
        }
        let Some((rec, rest)) = self.bytes.split_first_chunk::<RECORD>() else {
            self.corrupt += 1;
            self.bytes = &[];
            return None;
        };
        self.bytes = rest;
        let time_us = u64::from_le_bytes(rec[0..8].try_into().unwrap_or_default());
        let raw = u32::from_le_bytes(rec[8..12].try_into().unwrap_or_default());
        let len = rec[12];
        let payload = &rec[13..21];
        let id = if raw & 0x8000_0000 != 0 {
            ExtendedId::new(raw & 0x1FFF_FFFF).map(Id::Extended)
        } else {
            StandardId::new(raw as u16).map(Id::Standard)
        };
        let data = payload.get(..usize::from(len)).unwrap_or(&[]);
        match id
            .filter(|_| len <= 8)
            .and_then(|id| CanFrame::new(id, data))
        {
            Some(can) => Some(Frame { time_us, can }),
            None => {
                self.corrupt += 1;
                self.bytes = &[];
                None
            }
        }
    }
}
