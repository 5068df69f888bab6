//! `rig-check trace --log LOG`: every engine step of a host replay, one `STEP` line each, in
//! the format the firmware prints with its `trace` feature, so the first step where target
//! and host part can be found with `diff` (docs/timing.md, "When the events differ").

use std::path::Path;

use anyhow::Result;
use edrf_host::config::VehicleConfig;
use edrf_host::pipeline::{Sink, Step};
use edrf_host::replay::{replay_file, Options};
use edrf_host::report::LevelChange;

/// Prints each step.
struct Printer;

/// One step as a line: time, cycle, status, levels and every object's F as bits.
pub fn line(
    t_us: u64,
    cycle: u32,
    status: u8,
    fcw: u8,
    cut_in: u8,
    objects: &[(u8, u32)],
) -> String {
    let mut s = format!("STEP t_us={t_us} cycle={cycle} status={status} fcw={fcw} cut_in={cut_in}");
    for (id, bits) in objects {
        s.push_str(&format!(" {id}:{bits:08x}"));
    }
    s
}

impl Sink for Printer {
    fn level_change(&mut self, _: &LevelChange) {}
    fn stepped(&mut self, step: &Step<'_>) {
        let o = step.outputs;
        let objects: Vec<(u8, u32)> = o
            .objects
            .iter()
            .map(|r| (r.id, r.why.f.to_bits()))
            .collect();
        println!(
            "{}",
            line(
                step.t.as_micros(),
                o.cycle,
                o.status as u8,
                o.fcw.level as u8,
                o.cut_in.level as u8,
                &objects
            )
        );
    }
}

/// Replays `log` with the default vehicle and prints every step.
pub fn run(log: &Path) -> Result<()> {
    let opts = Options {
        skip_bad: false,
        progress: false,
        until_us: None,
    };
    replay_file(log, &VehicleConfig::default(), opts, &mut Printer)
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    Ok(())
}
