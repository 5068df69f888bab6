//! Iterates the frame tables that build.rs embeds (layout documented there).

use embedded_can::{ExtendedId, Id, StandardId};

/// Bytes per record.
const RECORD: usize = 21;

/// One embedded frame.
pub struct Frame {
    /// Log time, µs since the Unix epoch.
    pub time_us: u64,
    /// Identifier.
    pub id: Id,
    /// Payload length.
    pub len: u8,
    /// Payload, zero padded.
    pub data: [u8; 8],
}

impl Frame {
    /// The payload.
    pub fn data(&self) -> &[u8] {
        &self.data[..usize::from(self.len)]
    }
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
        let mut data = [0u8; 8];
        data.copy_from_slice(&rec[13..21]);
        let id = if raw & 0x8000_0000 != 0 {
            ExtendedId::new(raw & 0x1FFF_FFFF).map(Id::Extended)
        } else {
            StandardId::new(raw as u16).map(Id::Standard)
        };
        match (id, len <= 8) {
            (Some(id), true) => Some(Frame {
                time_us,
                id,
                len,
                data,
            }),
            _ => {
                self.corrupt += 1;
                self.bytes = &[];
                None
            }
        }
    }
}

/// The frame goes straight into the assembler, as a CAN driver's frame would.
impl embedded_can::Frame for Frame {
    fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        if data.len() > 8 {
            return None;
        }
        let mut buf = [0u8; 8];
        buf[..data.len()].copy_from_slice(data);
        Some(Frame {
            time_us: 0,
            id: id.into(),
            len: data.len() as u8,
            data: buf,
        })
    }
    /// The fixtures hold data frames only (build.rs refuses anything else).
    fn new_remote(_id: impl Into<Id>, _dlc: usize) -> Option<Self> {
        None
    }
    fn is_extended(&self) -> bool {
        matches!(self.id, Id::Extended(_))
    }
    fn is_remote_frame(&self) -> bool {
        false
    }
    fn id(&self) -> Id {
        self.id
    }
    fn dlc(&self) -> usize {
        usize::from(self.len)
    }
    fn data(&self) -> &[u8] {
        Frame::data(self)
    }
}
