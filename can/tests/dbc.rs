//! The codec's signal tables against `dbc/edrf.dbc`, parsed with can-dbc: every message and
//! signal in both, with the same ID, DLC, start bit, length, byte order, sign, factor and
//! offset.

use can_dbc::{ByteOrder as DbcOrder, Dbc, MessageId, ValueType};
use edrf_can::wire::{ByteOrder, MESSAGES};

fn dbc() -> Dbc {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/dbc/edrf.dbc"))
        .expect("read dbc/edrf.dbc");
    Dbc::try_from(text.as_str()).expect("parse dbc/edrf.dbc")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn every_codec_signal_matches_the_dbc() {
    let dbc = dbc();
    let mut checked = 0;
    for spec in MESSAGES {
        let msg = dbc
            .messages
            .iter()
            .find(|m| m.id == MessageId::Standard(spec.id))
            .unwrap_or_else(|| panic!("{} ({:#x}) missing from the DBC", spec.name, spec.id));
        assert_eq!(msg.name, spec.name, "name of {:#x}", spec.id);
        assert_eq!(msg.size, u64::from(spec.dlc), "DLC of {}", spec.name);
        assert_eq!(
            msg.signals.len(),
            spec.signals.len(),
            "signal count of {}",
            spec.name
        );
        for sig in spec.signals {
            let d = msg
                .signals
                .iter()
                .find(|s| s.name == sig.name)
                .unwrap_or_else(|| panic!("{}.{} missing from the DBC", spec.name, sig.name));
            let what = format!("{}.{}", spec.name, sig.name);
            assert_eq!(d.start_bit, u64::from(sig.start), "start bit of {what}");
            assert_eq!(d.size, u64::from(sig.len), "length of {what}");
            let order = match sig.order {
                ByteOrder::Motorola => DbcOrder::BigEndian,
                ByteOrder::Intel => DbcOrder::LittleEndian,
            };
            assert_eq!(d.byte_order, order, "byte order of {what}");
            let vt = if sig.signed {
                ValueType::Signed
            } else {
                ValueType::Unsigned
            };
            assert_eq!(d.value_type, vt, "value type of {what}");
            assert!(
                close(d.factor, sig.factor),
                "factor of {what}: {} vs {}",
                d.factor,
                sig.factor
            );
            assert!(
                close(d.offset, sig.offset),
                "offset of {what}: {} vs {}",
                d.offset,
                sig.offset
            );
            assert_eq!(d.unit, sig.unit, "unit of {what}");
            assert!(
                sig.end_byte() <= usize::from(spec.dlc),
                "{what} runs past the DLC"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 62);
}

#[test]
fn the_dbc_has_no_message_the_codec_lacks() {
    let dbc = dbc();
    for m in &dbc.messages {
        let MessageId::Standard(id) = m.id else {
            panic!("{} has an extended ID", m.name)
        };
        assert!(
            MESSAGES.iter().any(|s| s.id == id),
            "{} ({id:#x}) is in the DBC but not in the codec",
            m.name
        );
    }
}

#[test]
fn no_two_signals_of_a_message_share_a_bit() {
    for spec in MESSAGES {
        let mut used = [false; 64];
        for sig in spec.signals {
            let mut buf = [0u8; 8];
            sig.set(&mut buf, sig.max_raw());
            for (bit, slot) in used.iter_mut().enumerate() {
                if buf[bit / 8] & (1 << (bit % 8)) != 0 {
                    assert!(!*slot, "{}.{} overlaps bit {bit}", spec.name, sig.name);
                    *slot = true;
                }
            }
            assert_eq!(sig.get(&buf), sig.max_raw());
        }
    }
}

#[test]
fn project_ids_are_clear_of_every_radar_range() {
    // The ARS408 ranges (0x200-0x27F, 0x300-0x37F, 0x400-0x47F, 0x600-0x67F, 0x700-0x77F)
    // for sensor IDs 0..=7.
    for spec in MESSAGES.iter().filter(|s| !s.shifts_with_sensor_id) {
        for base in [0x200u16, 0x300, 0x400, 0x600, 0x700] {
            assert!(
                !(base..base + 0x80).contains(&spec.id),
                "{} {:#x} inside {base:#x}..",
                spec.name,
                spec.id
            );
        }
    }
}
