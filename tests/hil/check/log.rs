//! Candump logs as the checker needs them: every line parsed with the host's own parser, no
//! line dropped (a bad line is an error with its file and line number).

use std::fs;
use std::path::Path;

use anyhow::{bail, Context, Result};
use edrf_host::candump::{self, Frame};

/// One data frame of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rec {
    /// Receive time, µs since the Unix epoch.
    pub t_us: u64,
    /// The interface as logged.
    pub iface: String,
    /// Identifier (11 or 29 bits).
    pub id: u32,
    /// A 29-bit identifier.
    pub extended: bool,
    /// Payload.
    pub data: Vec<u8>,
}

/// Reads every data frame of a log. Remote and error frames are refused: neither the fixtures
/// nor `edrf` produce them, so one in a capture is itself a finding.
pub fn read(path: &Path) -> Result<Vec<Rec>> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let parsed = candump::parse_line(line)
            .map_err(|e| anyhow::anyhow!("{}:{}: {e}: {line:?}", path.display(), n + 1))?;
        let Some(l) = parsed else { continue };
        match l.frame {
            Frame::Data(d) => out.push(Rec {
                t_us: l.time_us,
                iface: l.iface,
                id: d.raw_id(),
                extended: matches!(d.id(), embedded_can::Id::Extended(_)),
                data: d.data().to_vec(),
            }),
            other => bail!("{}:{}: not a data frame: {other:?}", path.display(), n + 1),
        }
    }
    Ok(out)
}

/// Writes frames in the `candump -l` format.
pub fn write(path: &Path, recs: &[Rec]) -> Result<()> {
    let mut text = String::with_capacity(recs.len() * 40);
    for r in recs {
        let id = if r.extended {
            format!("{:08X}", r.id)
        } else {
            format!("{:03X}", r.id)
        };
        let data: String = r.data.iter().map(|b| format!("{b:02X}")).collect();
        text.push_str(&format!(
            "({}.{:06}) {} {id}#{data}\n",
            r.t_us / 1_000_000,
            r.t_us % 1_000_000,
            r.iface
        ));
    }
    fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
