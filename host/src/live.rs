//! `edrf run`: the pipeline on a live SocketCAN bus.
//!
//! The loop reads with a short timeout so the assembler's timeouts and Ctrl-C are served
//! even on a silent bus. A socket error that means "the bus went away" (interface down or
//! removed, controller bus-off) does not end the run: the socket is dropped and reopened with
//! a growing back-off, and the engine keeps stepping on timeouts meanwhile, so the status
//! frames it would send say `input_timeout` rather than stale warnings.

use std::io;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use edrf_core::Timestamp;
use socketcan::{CanFrame, CanSocket, EmbeddedFrame, Socket, SocketOptions};

use crate::candump::DataFrame;
use crate::config::VehicleConfig;
use crate::error::Failure;
use crate::pipeline::{Pipeline, Sink};
use crate::report::{LevelChange, Summary};

/// `ARPHRD_CAN` from `<linux/if_arp.h>`: the link type of every SocketCAN interface.
const ARPHRD_CAN: u32 = 280;
/// Read timeout: the pipeline's tick period, so timeouts fire within 10 ms of being due.
const READ_TIMEOUT: Duration = Duration::from_millis(10);
/// First and largest delay between reopen attempts.
const BACKOFF_MIN: Duration = Duration::from_millis(100);
const BACKOFF_MAX: Duration = Duration::from_secs(2);

/// Checks that `iface` exists and is a CAN interface, from sysfs, so the user gets "not a
/// CAN interface" rather than the kernel's generic bind error.
pub fn check_interface(iface: &str, sysfs: &Path) -> Result<(), Failure> {
    if iface.is_empty() || iface.contains('/') || iface.len() > 15 {
        return Err(Failure::bad_input(format!(
            "interface {iface:?}: not a valid interface name"
        )));
    }
    let dir = sysfs.join(iface);
    if !dir.exists() {
        return Err(Failure::bad_input(format!(
            "interface {iface:?} does not exist"
        )));
    }
    let kind = std::fs::read_to_string(dir.join("type"))
        .ok()
        .and_then(|t| t.trim().parse::<u32>().ok());
    match kind {
        Some(ARPHRD_CAN) => Ok(()),
        Some(other) => Err(Failure::bad_input(format!(
            "interface {iface:?} is not a CAN interface (link type {other}, CAN is {ARPHRD_CAN})"
        ))),
        None => Err(Failure::bad_input(format!(
            "interface {iface:?}: cannot read its link type from {}",
            dir.join("type").display()
        ))),
    }
}

fn open(iface: &str) -> io::Result<CanSocket> {
    let sock = CanSocket::open(iface)?;
    // All error classes: bus-off, controller problems and protocol violations are counted.
    sock.set_error_filter_accept_all()?;
    sock.set_read_timeout(READ_TIMEOUT)?;
    sock.set_write_timeout(READ_TIMEOUT)?;
    Ok(sock)
}

/// Errors that mean the bus or the interface went away, not that the program is wrong.
fn is_bus_gone(e: &io::Error) -> bool {
    matches!(
        e.raw_os_error(),
        Some(libc_codes::ENETDOWN)
            | Some(libc_codes::ENODEV)
            | Some(libc_codes::ENXIO)
            | Some(libc_codes::ENOBUFS)
            | Some(libc_codes::EIO)
    )
}

/// The errno values, spelt out so this module does not need the libc crate.
mod libc_codes {
    pub const EIO: i32 = 5;
    pub const ENXIO: i32 = 6;
    pub const ENODEV: i32 = 19;
    pub const ENOBUFS: i32 = 105;
    pub const ENETDOWN: i32 = 100;
}

struct LiveSink<'a, F: FnMut(&LevelChange)> {
    socket: Option<&'a CanSocket>,
    listen_only: bool,
    on_change: F,
}

impl<F: FnMut(&LevelChange)> Sink for LiveSink<'_, F> {
    fn level_change(&mut self, change: &LevelChange) {
        (self.on_change)(change);
    }
    fn send(&mut self, frame: &DataFrame) -> Result<(), String> {
        if self.listen_only {
            return Ok(());
        }
        let sock = self.socket.ok_or_else(|| "bus down".to_string())?;
        let out = CanFrame::new(frame.id(), frame.data())
            .ok_or_else(|| "frame does not fit classic CAN".to_string())?;
        sock.write_frame(&out).map_err(|e| e.to_string())
    }
}

/// Runs until Ctrl-C or `duration`; returns the summary. `on_change` gets every level
/// change as it happens.
pub fn run(
    iface: &str,
    cfg: &VehicleConfig,
    duration: Option<Duration>,
    listen_only: bool,
    mut on_change: impl FnMut(&LevelChange),
) -> Result<Summary, Failure> {
    check_interface(iface, Path::new("/sys/class/net"))?;
    let mut socket = Some(open(iface).map_err(|e| {
        Failure::bad_input(format!(
            "interface {iface:?}: cannot open a CAN socket: {e}"
        ))
    })?);
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        // A second handler cannot be installed in one process; that only happens in tests
        // that call `run` twice, where Ctrl-C is not used.
        if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst)) {
            tracing::warn!("Ctrl-C handler not installed: {e}");
        }
    }
    let mut pipeline = Pipeline::new(cfg);
    let start = Instant::now();
    let now = |start: Instant| Timestamp::from_micros(start.elapsed().as_micros() as u64);
    let mut backoff = BACKOFF_MIN;
    let mut next_reopen = Instant::now();
    tracing::info!("listening on {iface}");
    while !stop.load(Ordering::SeqCst) {
        if duration.is_some_and(|d| start.elapsed() >= d) {
            break;
        }
        let Some(sock) = socket.as_ref() else {
            // Bus down: keep the engine stepping on timeouts, and retry the socket.
            let mut sink = LiveSink {
                socket: None,
                listen_only,
                on_change: &mut on_change,
            };
            pipeline.tick(now(start), &mut sink);
            if Instant::now() >= next_reopen {
                match open(iface) {
                    Ok(s) => {
                        tracing::warn!("{iface}: bus back, socket reopened");
                        pipeline.summary_mut().reconnects += 1;
                        socket = Some(s);
                        backoff = BACKOFF_MIN;
                    }
                    Err(e) => {
                        tracing::debug!("{iface}: reopen failed: {e}; next try in {backoff:?}");
                        next_reopen = Instant::now() + backoff;
                        backoff = (backoff * 2).min(BACKOFF_MAX);
                    }
                }
            }
            std::thread::sleep(READ_TIMEOUT);
            continue;
        };
        let read = sock.read_frame();
        let t = now(start);
        let mut sink = LiveSink {
            socket: Some(sock),
            listen_only,
            on_change: &mut on_change,
        };
        match read {
            Ok(CanFrame::Data(f)) => match edrf_can::CanFrame::new(f.id(), f.data()) {
                Some(frame) => pipeline.push(&frame, t, &mut sink),
                None => pipeline.ignore("bad_length"),
            },
            Ok(CanFrame::Remote(f)) => match edrf_can::CanFrame::new_remote(f.id(), f.dlc()) {
                Some(frame) => pipeline.push(&frame, t, &mut sink),
                None => pipeline.ignore("bad_length"),
            },
            Ok(CanFrame::Error(e)) => {
                let frame = edrf_can::CanFrame::error(e.error_bits(), e.data());
                pipeline.push(&frame, t, &mut sink);
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::TimedOut | io::ErrorKind::WouldBlock
                ) =>
            {
                pipeline.tick(t, &mut sink);
            }
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if is_bus_gone(&e) => {
                tracing::warn!("{iface}: bus gone ({e}); reopening");
                pipeline.summary_mut().bus_errors += 1;
                socket = None;
                next_reopen = Instant::now() + backoff;
            }
            Err(e) => {
                return Err(Failure::failed(format!(
                    "interface {iface:?}: read failed: {e}"
                )));
            }
        }
    }
    Ok(pipeline.finish(now(start)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fake_sysfs(entries: &[(&str, &str)]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "edrf-sysfs-{}-{}",
            std::process::id(),
            entries.len()
        ));
        for (name, kind) in entries {
            std::fs::create_dir_all(dir.join(name)).unwrap();
            std::fs::write(dir.join(name).join("type"), kind).unwrap();
        }
        dir
    }

    #[test]
    fn interface_checks_name_the_interface() {
        let sysfs = fake_sysfs(&[("can0", "280\n"), ("eth0", "1\n")]);
        assert!(check_interface("can0", &sysfs).is_ok());
        let e = check_interface("eth0", &sysfs).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(e.message.contains("\"eth0\" is not a CAN interface"), "{e}");
        let e = check_interface("nope7", &sysfs).unwrap_err();
        assert!(e.message.contains("\"nope7\" does not exist"), "{e}");
        assert_eq!(check_interface("../x", &sysfs).unwrap_err().code, 2);
    }

    #[test]
    fn bus_gone_errors_are_recoverable_and_others_are_not() {
        assert!(is_bus_gone(&io::Error::from_raw_os_error(100)));
        assert!(is_bus_gone(&io::Error::from_raw_os_error(19)));
        assert!(!is_bus_gone(&io::Error::from_raw_os_error(22)));
    }
}
