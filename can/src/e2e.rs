//! End-to-end protection of the project's own frames, after AUTOSAR E2E Profile 1.
//!
//! Layout, the same in every project frame: byte 0 is the CRC, the low nibble of byte 1 is the
//! 4-bit alive counter. The CRC is CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final
//! XOR 0xFF, no reflection; check value 0x4B over "123456789") computed over the 16-bit data
//! ID, **low byte first then high byte** (Profile 1's "both bytes" data-ID mode), followed by
//! payload bytes 1..DLC (everything but the CRC byte itself).
//!
//! Deviation from Profile 1: the counter runs through all 16 values 0..=15 instead of
//! skipping 15, because nothing on this network gives 15 a special meaning and a full nibble
//! keeps the receiver's arithmetic plain modulo 16.

/// Data ID of the EDRF_Warning frame (0x5E0).
pub const DATA_ID_WARNING: u16 = 0x5E0A;
/// Data ID of the EDRF_Status heartbeat (0x5E1).
pub const DATA_ID_STATUS: u16 = 0x5E1B;
/// Data ID of the EDRF_Steering input (0x3E0).
pub const DATA_ID_STEERING: u16 = 0x3E0C;

/// CRC-8 SAE J1850 of `bytes`, continuing from `crc` (pass 0xFF to start). The final XOR is
/// applied by [`crc8_finish`].
fn crc8_update(mut crc: u8, bytes: &[u8]) -> u8 {
    for &b in bytes {
        crc ^= b;
        for _ in 0..8 {
            crc = if crc & 0x80 != 0 {
                (crc << 1) ^ 0x1D
            } else {
                crc << 1
            };
        }
    }
    crc
}

const fn crc8_finish(crc: u8) -> u8 {
    crc ^ 0xFF
}

/// Plain CRC-8 SAE J1850 of `bytes`.
pub fn crc8_sae_j1850(bytes: &[u8]) -> u8 {
    crc8_finish(crc8_update(0xFF, bytes))
}

/// The E2E CRC of a project frame: over the data ID (low byte, high byte) and
/// `payload[1..]`.
pub fn frame_crc(data_id: u16, payload: &[u8]) -> u8 {
    let id = data_id.to_le_bytes();
    let crc = crc8_update(0xFF, &id);
    crc8_finish(crc8_update(crc, payload.get(1..).unwrap_or(&[])))
}

/// The alive counter of a project frame.
pub fn counter_of(payload: &[u8]) -> u8 {
    payload.get(1).map_or(0, |b| b & 0x0F)
}

/// Error of the E2E layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum E2eError {
    /// The CRC does not match: corrupted frame, or a frame with another data ID.
    BadCrc {
        /// CRC computed over the received bytes.
        computed: u8,
        /// CRC in the frame.
        received: u8,
    },
    /// The counter did not advance: the same frame again, or a stuck sender.
    Repeated {
        /// The counter received.
        counter: u8,
    },
    /// The counter advanced by more than one: frames were lost in between.
    Jump {
        /// The counter expected.
        expected: u8,
        /// The counter received.
        got: u8,
    },
}

impl core::fmt::Display for E2eError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            E2eError::BadCrc { computed, received } => {
                write!(
                    f,
                    "bad CRC: computed {computed:#04x}, frame has {received:#04x}"
                )
            }
            E2eError::Repeated { counter } => write!(f, "alive counter repeated ({counter})"),
            E2eError::Jump { expected, got } => {
                write!(f, "alive counter jumped: expected {expected}, got {got}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for E2eError {}

/// The sending side: writes the counter and the CRC, then advances the counter.
#[derive(Clone, Debug)]
pub struct E2eSender {
    data_id: u16,
    counter: u8,
}

impl E2eSender {
    /// A sender for `data_id`, starting at counter 0.
    pub const fn new(data_id: u16) -> Self {
        Self {
            data_id,
            counter: 0,
        }
    }

    /// The counter the next frame will carry.
    pub fn next_counter(&self) -> u8 {
        self.counter
    }

    /// Protects `payload` (at least 2 bytes; shorter buffers are left untouched).
    pub fn protect(&mut self, payload: &mut [u8]) {
        if payload.len() < 2 {
            return;
        }
        payload[1] = (payload[1] & 0xF0) | self.counter;
        payload[0] = frame_crc(self.data_id, payload);
        self.counter = (self.counter + 1) & 0x0F;
    }
}

/// The receiving side: checks the CRC and that the counter advanced by exactly one.
#[derive(Clone, Debug)]
pub struct E2eReceiver {
    data_id: u16,
    last: Option<u8>,
}

impl E2eReceiver {
    /// A receiver for `data_id`. The first frame it sees sets the counter reference.
    pub const fn new(data_id: u16) -> Self {
        Self {
            data_id,
            last: None,
        }
    }

    /// Checks one frame's payload. A frame with a bad CRC leaves the counter reference alone;
    /// a jump re-synchronises to the received counter, so one loss gives one error.
    pub fn check(&mut self, payload: &[u8]) -> Result<u8, E2eError> {
        let computed = frame_crc(self.data_id, payload);
        let received = payload.first().copied().unwrap_or(0);
        if computed != received || payload.len() < 2 {
            return Err(E2eError::BadCrc { computed, received });
        }
        let got = counter_of(payload);
        let last = self.last.replace(got);
        match last {
            None => Ok(got),
            Some(prev) if prev == got => Err(E2eError::Repeated { counter: got }),
            Some(prev) if (prev + 1) & 0x0F == got => Ok(got),
            Some(prev) => Err(E2eError::Jump {
                expected: (prev + 1) & 0x0F,
                got,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn j1850_check_value() {
        assert_eq!(crc8_sae_j1850(b"123456789"), 0x4B);
    }

    #[test]
    fn data_id_low_byte_first() {
        let payload = [0u8, 0x05, 1, 2, 3, 4, 5, 6];
        let manual = crc8_sae_j1850(&[0x0A, 0x5E, 0x05, 1, 2, 3, 4, 5, 6]);
        assert_eq!(frame_crc(DATA_ID_WARNING, &payload), manual);
    }

    #[test]
    fn sender_receiver_round_trip_and_errors() {
        let mut tx = E2eSender::new(DATA_ID_STATUS);
        let mut rx = E2eReceiver::new(DATA_ID_STATUS);
        let mut frames = [[0u8; 8]; 20];
        for (i, f) in frames.iter_mut().enumerate() {
            f[2] = i as u8;
            tx.protect(f);
        }
        for f in &frames[..17] {
            assert!(rx.check(f).is_ok());
        }
        assert_eq!(counter_of(&frames[16]), 0);
        assert_eq!(
            rx.check(&frames[16]),
            Err(E2eError::Repeated { counter: 0 })
        );
        assert_eq!(
            rx.check(&frames[19]),
            Err(E2eError::Jump {
                expected: 1,
                got: 3
            })
        );
        let mut bad = frames[19];
        bad[5] ^= 0x10;
        assert!(matches!(rx.check(&bad), Err(E2eError::BadCrc { .. })));
        // Another data ID fails the CRC even though the bytes are intact.
        let mut other = E2eReceiver::new(DATA_ID_WARNING);
        assert!(matches!(
            other.check(&frames[0]),
            Err(E2eError::BadCrc { .. })
        ));
    }
}
