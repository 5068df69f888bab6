//! The integrator's driver loop around one fixture: frames → assembler → engine → warning
//! frames, with the engine step measured.
//!
//! It mirrors the host's `edrf_host::pipeline::Pipeline` step for step, because the firmware
//! must give the same warning events as `edrf replay` on the same log:
//! - times are µs since the log's first frame;
//! - the assembler's timeouts are polled from a 10 ms tick replayed in log time before each
//!   frame, and every event a push or poll leaves is drained;
//! - the engine steps on every complete cycle and on every dropped one (with no snapshot),
//!   never on a stray event;
//! - a tick that stepped nothing steps the engine with no snapshot once the last step is
//!   `timeouts.object_list_ms` old (the watchdog), but only after the first frame;
//! - a level change is reported with the object the warning was about.

use cortex_m_semihosting::hprintln;
use edrf_can::assemble::{Assembler, Event};
use edrf_can::output::WarningEncoder;
use edrf_core::{Engine, Level, Outputs, Timestamp, WarningKind};

use crate::clock::Clock;
use crate::config;
use crate::frames::Frames;
use crate::stats::Costs;

/// The ECU's timeout tick, µs (the host's `pipeline::TICK_US`).
const TICK_US: u64 = 10_000;

/// What happened in one replay.
pub struct Replayed {
    /// Engine step costs.
    pub costs: Costs,
    /// Warning level changes printed.
    pub events: u32,
    /// Warning frames encoded.
    pub frames_sent: u32,
    /// Table records that did not decode.
    pub corrupt: u32,
    /// Most F work units one step spent (`Engine::risk_work_spent`).
    pub max_units: u32,
    /// Steps in which some F search ran out of the work budget.
    pub incomplete: u32,
}

struct Loop<'c, 'e> {
    name: &'static str,
    clock: &'c Clock,
    assembler: Assembler,
    engine: &'e mut Engine,
    encoder: WarningEncoder,
    next_tick: u64,
    watchdog_us: u64,
    last_step: Option<u64>,
    frames_seen: u32,
    levels: [(Level, Option<u8>); 2],
    out: Replayed,
}

enum Step {
    Cycle,
    Dropped,
    Skip,
}

fn classify(ev: Option<Event<'_>>) -> Option<Step> {
    Some(match ev? {
        Event::Cycle(_) => Step::Cycle,
        Event::Dropped(_) => Step::Dropped,
        Event::Stray(_) => Step::Skip,
    })
}

fn kind_name(kind: WarningKind) -> &'static str {
    match kind {
        WarningKind::Fcw => "fcw",
        WarningKind::CutIn => "cut_in",
    }
}

fn level_name(level: Level) -> &'static str {
    match level {
        Level::Off => "off",
        Level::Caution => "caution",
        Level::Warning => "warning",
    }
}

impl Loop<'_, '_> {
    /// Handles `first` and every further event; true if the engine stepped.
    fn drain(&mut self, first: Option<Step>, t: Timestamp) -> bool {
        let mut next = first;
        let mut stepped = false;
        while let Some(step) = next {
            match step {
                Step::Cycle => self.step(true, t),
                Step::Dropped => self.step(false, t),
                Step::Skip => {}
            }
            stepped |= !matches!(step, Step::Skip);
            next = classify(self.assembler.poll(t));
        }
        stepped
    }

    fn step(&mut self, with_snapshot: bool, t: Timestamp) {
        let ego = self.assembler.ego();
        let snapshot = with_snapshot.then(|| self.assembler.snapshot());
        self.last_step = Some(t.as_micros());
        let t0 = self.clock.now();
        self.engine.step(&ego, snapshot, t);
        let t1 = self.clock.now();
        self.out.costs.push(Clock::elapsed(t0, t1));
        let out = self.engine.outputs();
        self.out.max_units = self.out.max_units.max(self.engine.risk_work_spent());
        if out.objects.iter().any(|o| o.f_evaluated && !o.f_complete) {
            self.out.incomplete += 1;
        }
        #[cfg(feature = "trace")]
        trace(t, out);
        report(self.name, &mut self.levels, &mut self.out.events, out, t);
        let _payload = self.encoder.encode(out);
        self.out.frames_sent += 1;
    }

    fn tick(&mut self, now: u64) {
        while self.next_tick <= now {
            let t = Timestamp::from_micros(self.next_tick);
            self.next_tick += TICK_US;
            let first = classify(self.assembler.poll(t));
            if !self.drain(first, t) && self.watchdog_due(t) {
                self.step(false, t);
            }
        }
    }

    fn watchdog_due(&self, t: Timestamp) -> bool {
        let since = self.last_step.unwrap_or(0);
        self.frames_seen > 0 && t.as_micros().saturating_sub(since) >= self.watchdog_us
    }
}

/// The host's `rig-check trace` line for this step.
#[cfg(feature = "trace")]
fn trace(t: Timestamp, out: &Outputs) {
    use core::fmt::Write as _;
    let mut line: heapless::String<1024> = heapless::String::new();
    let _ = write!(
        line,
        "STEP t_us={} cycle={} status={} fcw={} cut_in={}",
        t.as_micros(),
        out.cycle,
        out.status as u8,
        out.fcw.level as u8,
        out.cut_in.level as u8
    );
    for r in &out.objects {
        let _ = write!(line, " {}:{:08x}", r.id, r.why.f.to_bits());
    }
    hprintln!("{}", line);
}

fn report(
    name: &str,
    levels: &mut [(Level, Option<u8>); 2],
    events: &mut u32,
    out: &Outputs,
    t: Timestamp,
) {
    for (i, (kind, w)) in [
        (WarningKind::Fcw, &out.fcw),
        (WarningKind::CutIn, &out.cut_in),
    ]
    .into_iter()
    .enumerate()
    {
        let (prev, prev_obj) = levels[i];
        let object = w.object.or(prev_obj);
        if w.level != prev {
            *events += 1;
            match object {
                Some(o) => hprintln!(
                    "EVENT {} t_us={} cycle={} kind={} level={} object={} f={:e}",
                    name,
                    t.as_micros(),
                    out.cycle,
                    kind_name(kind),
                    level_name(w.level),
                    o,
                    w.why.f
                ),
                None => hprintln!(
                    "EVENT {} t_us={} cycle={} kind={} level={} object=none f={:e}",
                    name,
                    t.as_micros(),
                    out.cycle,
                    kind_name(kind),
                    level_name(w.level),
                    w.why.f
                ),
            }
        }
        levels[i] = (w.level, object);
    }
}

/// Replays one embedded fixture through `engine` (reset first) and prints its events and
/// per-step costs.
pub fn run(name: &'static str, table: &[u8], clock: &Clock, engine: &mut Engine) -> Replayed {
    engine.reset();
    let mut lp = Loop {
        name,
        clock,
        assembler: Assembler::new(config::assembler()),
        engine,
        encoder: WarningEncoder::new(),
        next_tick: 0,
        watchdog_us: config::watchdog_us(),
        last_step: None,
        frames_seen: 0,
        levels: [(Level::Off, None); 2],
        out: Replayed {
            costs: Costs::new(),
            events: 0,
            frames_sent: 0,
            corrupt: 0,
            max_units: 0,
            incomplete: 0,
        },
    };
    let mut frames = Frames::new(table);
    let mut first = None;
    let mut last = 0;
    for frame in frames.by_ref() {
        let origin = *first.get_or_insert(frame.time_us);
        // As the host: a frame older than the previous one is replayed at the previous time.
        let t = frame.time_us.saturating_sub(origin).max(last);
        last = t;
        lp.tick(t);
        lp.frames_seen = lp.frames_seen.saturating_add(1);
        let ts = Timestamp::from_micros(t);
        let first = classify(lp.assembler.push(&frame.can, ts));
        lp.drain(first, ts);
    }
    lp.out.corrupt = frames.corrupt;
    lp.out
}
