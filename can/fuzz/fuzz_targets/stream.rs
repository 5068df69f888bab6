//! The fuzz input format and its run, shared by the cargo-fuzz target and by
//! `can/tests/fuzz_corpus.rs`, which replays the corpus on stable Rust.
//!
//! Input: a stream of frames, each `flags(1) id(2, or 4 when extended; big-endian) dlc(1)
//! data(dlc) dt_ms(1)`. Flags: bit 0 extended ID, bit 1 remote, bit 2 error frame; from the
//! first byte only, bits 3..5 the sensor ID, bit 6 quality expected, bit 7 extended
//! expected. Checked: nothing panics, and every snapshot is within the core's capacity with
//! distinct object IDs.

use edrf_can::{decode, Assembler, AssemblerConfig, CanFrame, Event};
use edrf_core::{Timestamp, MAX_OBJECTS};
use embedded_can::{ExtendedId, Frame, StandardId};

fn next_frame(data: &mut &[u8]) -> Option<(CanFrame, u64)> {
    let (&flags, rest) = data.split_first()?;
    let id_len = if flags & 1 != 0 { 4 } else { 2 };
    if rest.len() < id_len + 1 {
        return None;
    }
    let id = rest[..id_len]
        .iter()
        .fold(0u32, |a, &b| (a << 8) | u32::from(b));
    let dlc = usize::from(rest[id_len] % 9);
    let rest = &rest[id_len + 1..];
    if rest.len() < dlc + 1 {
        return None;
    }
    let payload = &rest[..dlc];
    let dt = u64::from(rest[dlc]);
    *data = &rest[dlc + 1..];
    let frame = if flags & 4 != 0 {
        CanFrame::error(id, payload)
    } else if flags & 1 != 0 {
        let id = ExtendedId::new(id & 0x1FFF_FFFF)?;
        if flags & 2 != 0 {
            CanFrame::new_remote(id, dlc)?
        } else {
            CanFrame::new(id, payload)?
        }
    } else {
        let id = StandardId::new((id & 0x7FF) as u16)?;
        if flags & 2 != 0 {
            CanFrame::new_remote(id, dlc)?
        } else {
            CanFrame::new(id, payload)?
        }
    };
    Some((frame, dt * 1000))
}

fn check(e: Option<Event<'_>>) {
    if let Some(Event::Cycle(s)) = e {
        assert!(s.objects.len() <= MAX_OBJECTS);
        let mut seen = [false; 256];
        for o in &s.objects {
            assert!(!seen[usize::from(o.id)], "duplicate object in a snapshot");
            seen[usize::from(o.id)] = true;
        }
    }
}

/// Runs one input through the decoder and the assembler.
pub fn run(input: &[u8]) {
    let Some(&flags) = input.first() else { return };
    let config = AssemblerConfig {
        sensor_id: (flags >> 3) & 7,
        expect_quality: flags & 0x40 != 0,
        expect_extended: flags & 0x80 != 0,
        ..AssemblerConfig::default()
    };
    let mut asm = Assembler::new(config);
    let mut data = input;
    let mut now = 0u64;
    while let Some((frame, dt)) = next_frame(&mut data) {
        now += dt;
        let _ = decode(&frame, config.sensor_id);
        check(asm.push(&frame, Timestamp(now)));
        loop {
            let e = asm.poll(Timestamp(now));
            let done = e.is_none();
            check(e);
            if done {
                break;
            }
        }
        let _ = asm.ego();
    }
}
