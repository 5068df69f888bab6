//! `edrf replay`: a candump log through the pipeline in log time.

use std::fs::File;
use std::io::{BufRead, BufReader, IsTerminal};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use edrf_core::Timestamp;
use indicatif::{ProgressBar, ProgressStyle};

use crate::candump::{parse_line, Frame};
use crate::config::VehicleConfig;
use crate::error::Failure;
use crate::pipeline::{Pipeline, Sink};
use crate::report::{bump, ComputeTime, LevelChange, Summary};

/// Options of one replay.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Count malformed lines and continue.
    pub skip_bad: bool,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Stop after the first frame later than this (µs since the first frame), for `render`.
    pub until_us: Option<u64>,
}

/// The result of one file.
#[derive(Clone, Debug)]
pub struct FileReport {
    /// The file.
    pub path: PathBuf,
    /// Level changes, in order.
    pub events: Vec<LevelChange>,
    /// The summary.
    pub summary: Summary,
    /// Compute-time samples, for the pooled total.
    pub samples: Vec<u64>,
}

/// Whether a progress bar belongs on this terminal.
pub fn progress_wanted() -> bool {
    std::io::stdout().is_terminal()
}

/// Replays one log into `sink`. Errors name the file, and for malformed lines the line
/// number and its text.
pub fn replay_file(
    path: &Path,
    cfg: &VehicleConfig,
    opts: Options,
    sink: &mut impl Sink,
) -> Result<(Summary, Vec<u64>), Failure> {
    let shown = path.display();
    let file = File::open(path).map_err(|e| Failure::bad_input(format!("{shown}: {e}")))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(Failure::bad_input(format!("{shown}: is a directory")));
    }
    let bar = opts.progress.then(|| {
        let len = file.metadata().map(|m| m.len()).unwrap_or(0);
        let bar = ProgressBar::new(len);
        if let Ok(style) = ProgressStyle::with_template("{bar:40} {bytes}/{total_bytes} {msg}") {
            bar.set_style(style);
        }
        bar.set_message(shown.to_string());
        bar
    });
    let mut reader = BufReader::new(file);
    let mut pipeline = Pipeline::new(cfg);
    let mut origin: Option<u64> = None;
    let mut last = Timestamp::from_micros(0);
    let mut buf = Vec::new();
    let mut line_no = 0usize;
    let mut bytes = 0u64;
    loop {
        buf.clear();
        let n = reader
            .read_until(b'\n', &mut buf)
            .map_err(|e| Failure::bad_input(format!("{shown}: read failed: {e}")))?;
        if n == 0 {
            break;
        }
        line_no += 1;
        bytes += n as u64;
        if let Some(bar) = &bar {
            if line_no.is_multiple_of(4096) {
                bar.set_position(bytes);
            }
        }
        let parsed = match std::str::from_utf8(&buf) {
            Ok(text) => parse_line(text).map_err(|e| (e.name(), e.to_string())),
            Err(_) => Err(("not_utf8", "line is not UTF-8".to_string())),
        };
        let line = match parsed {
            Ok(Some(line)) => line,
            Ok(None) => continue,
            Err((kind, message)) => {
                if opts.skip_bad {
                    bump(&mut pipeline.summary_mut().bad_lines, kind, 1);
                    tracing::debug!("{shown}:{line_no}: skipped: {message}");
                    continue;
                }
                let text = String::from_utf8_lossy(&buf);
                return Err(Failure::bad_input(format!(
                    "{shown}:{line_no}: {message}: {:?}",
                    text.trim_end()
                )));
            }
        };
        let first = *origin.get_or_insert(line.time_us);
        let mut t = Timestamp::from_micros(line.time_us.saturating_sub(first));
        if line.time_us < first || t < last {
            pipeline.summary_mut().time_reversals += 1;
            t = last;
        }
        if opts.until_us.is_some_and(|u| t.as_micros() > u) {
            break;
        }
        last = t;
        pipeline.push(&to_can(&line.frame), t, sink);
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let samples = pipeline.samples().to_vec();
    let mut summary = pipeline.finish(last);
    summary.file = Some(shown.to_string());
    tracing::info!(
        "{shown}: {line_no} lines, {} engine steps over {:.3} s of log",
        summary.cycles,
        summary.duration_s
    );
    Ok((summary, samples))
}

/// The `edrf-can` frame for a logged frame: remote and error frames go to the assembler too,
/// which counts them the way it would on the car.
pub fn to_can(frame: &Frame) -> edrf_can::CanFrame {
    use embedded_can::Frame as _;
    match frame {
        Frame::Data(d) => edrf_can::CanFrame::new(d.id(), d.data()),
        Frame::Remote { id, dlc } => edrf_can::CanFrame::new_remote(*id, usize::from(*dlc)),
        Frame::Error { class, data } => Some(edrf_can::CanFrame::error(*class, data)),
    }
    // Both constructors fail only beyond 8 bytes, which `DataFrame` and the remote DLC
    // parser already exclude; an error frame stands in so the impossible case is still
    // counted rather than lost.
    .unwrap_or_else(|| edrf_can::CanFrame::error(0, &[]))
}

struct Collect(Vec<LevelChange>);

impl Sink for Collect {
    fn level_change(&mut self, change: &LevelChange) {
        self.0.push(change.clone());
    }
}

/// The `*.log` files of a directory, sorted by name.
pub fn logs_in(dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", dir.display())))?;
    let mut logs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "log"))
        .collect();
    logs.sort();
    if logs.is_empty() {
        return Err(Failure::bad_input(format!(
            "{}: no *.log files in the directory",
            dir.display()
        )));
    }
    Ok(logs)
}

/// Replays many files on `jobs` threads. Results come back in the order of `paths`; each
/// is the file's report or its failure.
pub fn replay_many(
    paths: &[PathBuf],
    cfg: &VehicleConfig,
    opts: Options,
    jobs: usize,
) -> Vec<Result<FileReport, Failure>> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<FileReport, Failure>>>> =
        Mutex::new((0..paths.len()).map(|_| None).collect());
    let bar = opts.progress.then(|| ProgressBar::new(paths.len() as u64));
    let per_file = Options {
        progress: false,
        ..opts
    };
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, paths.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(path) = paths.get(i) else { break };
                let mut sink = Collect(Vec::new());
                let r = replay_file(path, cfg, per_file, &mut sink).map(|(summary, samples)| {
                    FileReport {
                        path: path.clone(),
                        events: sink.0,
                        summary,
                        samples,
                    }
                });
                if let Ok(mut slots) = results.lock() {
                    slots[i] = Some(r);
                }
                if let Some(bar) = &bar {
                    bar.inc(1);
                }
            });
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let slots = results.into_inner().unwrap_or_else(|p| p.into_inner());
    slots
        .into_iter()
        .zip(paths)
        .map(|(r, p)| {
            // A worker that panicked leaves its slot empty; report it instead of losing it.
            r.unwrap_or_else(|| Err(Failure::failed(format!("{}: worker failed", p.display()))))
        })
        .collect()
}

/// The total over several files, with percentiles of the pooled samples.
pub fn total(reports: &[&FileReport]) -> Summary {
    let mut total = Summary::default();
    let mut pooled = Vec::new();
    for r in reports {
        total.merge(&r.summary);
        pooled.extend_from_slice(&r.samples);
    }
    total.compute_us = ComputeTime::from_samples(&mut pooled);
    total
}
