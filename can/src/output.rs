//! The project's E2E-protected frames: encoders for the firmware, decoders for HIL tests and
//! integrators.

use crate::e2e::{self, E2eError, E2eReceiver, E2eSender};
use crate::frame::{classify, FrameError, MessageKind};
use crate::wire::{heartbeat, steering, warning};
use edrf_core::Outputs;
use embedded_can::StandardId;

/// Error of a stateful decoder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DecodeError {
    /// Not the expected message, or a bad frame.
    Frame(FrameError),
    /// Some other known message than the one this decoder reads.
    WrongMessage(MessageKind),
    /// The E2E check failed.
    E2e(E2eError),
}

impl From<FrameError> for DecodeError {
    fn from(e: FrameError) -> Self {
        DecodeError::Frame(e)
    }
}

impl From<E2eError> for DecodeError {
    fn from(e: E2eError) -> Self {
        DecodeError::E2e(e)
    }
}

impl core::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DecodeError::Frame(e) => write!(f, "{e}"),
            DecodeError::WrongMessage(k) => write!(f, "unexpected message {}", k.spec().name),
            DecodeError::E2e(e) => write!(f, "E2E: {e}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for DecodeError {}

fn frame_of<F: embedded_can::Frame>(kind: MessageKind, payload: &[u8; 8]) -> Option<F> {
    F::new(StandardId::new(kind.spec().id)?, payload)
}

/// A received E2E-protected message: its content and the alive counter it carried.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Protected<R> {
    /// The content.
    pub repr: R,
    /// The alive counter.
    pub counter: u8,
}

macro_rules! protected_codec {
    ($enc:ident, $dec:ident, $kind:expr, $data_id:expr, $module:ident, $what:literal) => {
        #[doc = concat!("Encodes ", $what, " frames: fills in the alive counter and the CRC.")]
        #[derive(Clone, Debug)]
        pub struct $enc {
            e2e: E2eSender,
        }

        impl Default for $enc {
            fn default() -> Self {
                Self::new()
            }
        }

        impl $enc {
            /// An encoder starting at alive counter 0.
            pub const fn new() -> Self {
                Self {
                    e2e: E2eSender::new($data_id),
                }
            }

            /// The payload for `repr`, protected; advances the alive counter.
            pub fn encode_repr(&mut self, repr: &$module::Repr) -> [u8; 8] {
                let mut payload = [0u8; 8];
                repr.emit(&mut $module::Packet::new_unchecked(&mut payload[..]));
                self.e2e.protect(&mut payload);
                payload
            }

            /// The frame for `repr`, in any frame type; `None` only if that type cannot hold
            /// an 8-byte standard frame.
            pub fn frame_repr<F: embedded_can::Frame>(
                &mut self,
                repr: &$module::Repr,
            ) -> Option<F> {
                frame_of($kind, &self.encode_repr(repr))
            }
        }

        #[doc = concat!("Decodes ", $what, " frames, checking CRC and alive counter.")]
        #[derive(Clone, Debug)]
        pub struct $dec {
            e2e: E2eReceiver,
        }

        impl Default for $dec {
            fn default() -> Self {
                Self::new()
            }
        }

        impl $dec {
            /// A decoder; the first frame sets the counter reference.
            pub const fn new() -> Self {
                Self {
                    e2e: E2eReceiver::new($data_id),
                }
            }

            /// Checks and decodes a payload already known to be this message.
            pub fn decode_payload(
                &mut self,
                payload: &[u8],
            ) -> Result<Protected<$module::Repr>, DecodeError> {
                let p = $module::Packet::new_checked(payload).map_err(|_| {
                    DecodeError::Frame(FrameError::WrongDlc {
                        kind: $kind,
                        dlc: payload.len().min(255) as u8,
                    })
                })?;
                let counter = self.e2e.check(payload)?;
                Ok(Protected {
                    repr: $module::Repr::parse(&p),
                    counter,
                })
            }

            /// Classifies, checks and decodes a frame.
            pub fn decode<F: embedded_can::Frame>(
                &mut self,
                frame: &F,
            ) -> Result<Protected<$module::Repr>, DecodeError> {
                let (kind, payload) = classify(frame, 0)?;
                if kind != $kind {
                    return Err(DecodeError::WrongMessage(kind));
                }
                self.decode_payload(payload)
            }
        }
    };
}

protected_codec!(
    WarningEncoder,
    WarningDecoder,
    MessageKind::Warning,
    e2e::DATA_ID_WARNING,
    warning,
    "EDRF_Warning (0x5E0)"
);
protected_codec!(
    StatusEncoder,
    StatusDecoder,
    MessageKind::Status,
    e2e::DATA_ID_STATUS,
    heartbeat,
    "EDRF_Status (0x5E1)"
);
protected_codec!(
    SteeringEncoder,
    SteeringDecoder,
    MessageKind::Steering,
    e2e::DATA_ID_STEERING,
    steering,
    "EDRF_Steering (0x3E0)"
);

impl WarningEncoder {
    /// The protected payload for one cycle of engine outputs.
    pub fn encode(&mut self, outputs: &Outputs) -> [u8; 8] {
        self.encode_repr(&warning::Repr::from_outputs(outputs))
    }

    /// The frame for one cycle of engine outputs.
    pub fn frame<F: embedded_can::Frame>(&mut self, outputs: &Outputs) -> Option<F> {
        self.frame_repr(&warning::Repr::from_outputs(outputs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::CanFrame;
    use edrf_core::{Level, ObjectRisk, Status, Warning, Why};

    fn outputs() -> Outputs {
        let mut o = Outputs {
            status: Status::Ok,
            ..Outputs::default()
        };
        o.fcw = Warning {
            level: Level::Caution,
            object: Some(12),
            why: Why {
                f: 1234.5,
                ttc: Some(2.31),
                ..Why::default()
            },
        };
        o.objects
            .push(ObjectRisk {
                id: 12,
                why: o.fcw.why,
                in_path: true,
                f_evaluated: true,
                f_complete: true,
            })
            .unwrap();
        o
    }

    #[test]
    fn warning_round_trip_through_frames() {
        let mut enc = WarningEncoder::new();
        let mut dec = WarningDecoder::new();
        let o = outputs();
        for _ in 0..20 {
            let f: CanFrame = enc.frame(&o).unwrap();
            let got = dec.decode(&f).unwrap().repr;
            assert_eq!(got.fcw, warning::LevelRaw::Caution);
            assert_eq!(got.cut_in, warning::LevelRaw::Off);
            assert_eq!(got.critical_object, Some(12));
            assert_eq!(got.source, warning::CriticalSource::Fcw);
            assert_eq!(got.ttc, Some(2.31));
            assert!((got.f.unwrap() / 1234.5 - 1.0).abs() < 2e-3);
            assert_eq!(got.status, warning::StatusRaw::Ok);
        }
    }

    #[test]
    fn warning_decoder_reports_crc_repeat_and_jump() {
        let mut enc = WarningEncoder::new();
        let mut dec = WarningDecoder::new();
        let o = outputs();
        let frames: [CanFrame; 4] = core::array::from_fn(|_| enc.frame(&o).unwrap());
        assert!(dec.decode(&frames[0]).is_ok());
        assert_eq!(
            dec.decode(&frames[0]),
            Err(DecodeError::E2e(E2eError::Repeated { counter: 0 }))
        );
        assert_eq!(
            dec.decode(&frames[3]),
            Err(DecodeError::E2e(E2eError::Jump {
                expected: 1,
                got: 3
            }))
        );
        let mut bytes = [0u8; 8];
        bytes.copy_from_slice(embedded_can::Frame::data(&frames[3]));
        bytes[3] ^= 1;
        let bad = CanFrame::standard(0x5E0, &bytes).unwrap();
        assert!(matches!(
            dec.decode(&bad),
            Err(DecodeError::E2e(E2eError::BadCrc { .. }))
        ));
        let status = CanFrame::standard(0x5E1, &bytes).unwrap();
        assert_eq!(
            dec.decode(&status),
            Err(DecodeError::WrongMessage(MessageKind::Status))
        );
    }

    #[test]
    fn no_warning_reports_highest_risk_object() {
        let mut o = outputs();
        o.fcw.level = Level::Off;
        o.fcw.object = None;
        let r = warning::Repr::from_outputs(&o);
        assert_eq!(r.source, warning::CriticalSource::HighestRisk);
        assert_eq!(r.critical_object, Some(12));
        let empty = warning::Repr::from_outputs(&Outputs::default());
        assert_eq!(empty.source, warning::CriticalSource::None);
        assert_eq!(empty.critical_object, None);
        assert_eq!(empty.f, None);
        assert_eq!(empty.status, warning::StatusRaw::NotAvailable);
    }
}
