//! Every candump log under `fixtures/` through the classifier and the assembler (quality and
//! extended frames learned from 0x201, else expected): nothing panics, and every log that
//! carries an object list yields complete cycles.

use edrf_can::{Assembler, AssemblerConfig, CanFrame, Event};
use edrf_core::Timestamp;
use embedded_can::{ExtendedId, Frame, StandardId};

/// One candump `-L` line: `(seconds) iface ID#DATA` or `ID#R`.
fn parse(line: &str) -> Option<(CanFrame, Timestamp)> {
    let mut w = line.split_whitespace();
    let ts = w.next()?.trim_start_matches('(').trim_end_matches(')');
    let (secs, frac) = ts.split_once('.')?;
    let us =
        secs.parse::<u64>().ok()? * 1_000_000 + format!("{frac:0<6}")[..6].parse::<u64>().ok()?;
    let (id, data) = w.nth(1)?.split_once('#')?;
    let raw = u32::from_str_radix(id, 16).ok()?;
    if data.starts_with('R') {
        let f = CanFrame::new_remote(StandardId::new(raw as u16)?, 0)?;
        return Some((f, Timestamp(us)));
    }
    let bytes: Vec<u8> = (0..data.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(data.get(i..i + 2)?, 16).ok())
        .collect::<Option<_>>()?;
    let f = if raw & 0x2000_0000 != 0 {
        CanFrame::error(raw & 0x1FFF_FFFF, &bytes)
    } else if id.len() > 3 {
        CanFrame::new(ExtendedId::new(raw)?, &bytes)?
    } else {
        CanFrame::new(StandardId::new(raw as u16)?, &bytes)?
    };
    Some((f, Timestamp(us)))
}

fn logs(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            logs(&p, out);
        } else if p.extension().is_some_and(|x| x == "log") {
            out.push(p);
        }
    }
}

#[test]
fn fixture_logs_assemble() {
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures"));
    let mut files = Vec::new();
    logs(root, &mut files);
    files.sort();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let mut asm = Assembler::new(AssemblerConfig::default());
        let (mut cycles, mut status_frames) = (0u32, 0u32);
        for (frame, t) in text.lines().filter_map(parse) {
            if frame.id() == StandardId::new(0x60A).unwrap().into() {
                status_frames += 1;
            }
            if let Some(Event::Cycle(_)) = asm.push(&frame, t) {
                cycles += 1;
            }
            while let Some(e) = asm.poll(t) {
                if let Event::Cycle(_) = e {
                    cycles += 1;
                }
            }
        }
        let d = asm.diagnostics();
        println!(
            "{}: {cycles} cycles of {status_frames}, dropped {}, bad frames {}, unknown IDs {}",
            path.file_name().unwrap().to_string_lossy(),
            d.dropped.cycles(),
            d.bad_frames(),
            d.unknown_ids
        );
        assert_eq!(cycles, d.cycles_complete);
        if status_frames > 2 {
            assert!(cycles > 0, "{}: no complete cycle", path.display());
        }
    }
}
