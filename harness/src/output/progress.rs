//! Progress display: on a terminal one line redrawn with `\r` (simulated
//! time, steps/s, ETA); otherwise a plain line per case every 10 % of its
//! simulated time and at least every [`LINE_EVERY`] of wall time (so that a
//! slow run is seen to move); nothing when quiet. Written to standard error.

use std::io::{IsTerminal, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Off a terminal, the longest wall time between two lines of a running
/// case.
pub const LINE_EVERY: Duration = Duration::from_secs(10);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Nothing.
    Quiet,
    /// One redrawn line.
    Terminal,
    /// Plain periodic lines.
    Lines,
}

impl Mode {
    /// The mode for standard error.
    pub fn detect(quiet: bool) -> Mode {
        if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Terminal
        } else {
            Mode::Lines
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct State {
    time: f64,
    steps: u64,
    started: Option<Instant>,
    finished: Option<Instant>,
    failed: bool,
}

/// Progress of one case, updated by its worker.
#[derive(Debug)]
pub struct Slot {
    /// Case name.
    pub name: String,
    /// Simulated end time (s).
    pub end_time: f64,
    state: Mutex<State>,
}

impl Slot {
    /// A case not started yet.
    pub fn new(name: &str, end_time: f64) -> Arc<Slot> {
        Arc::new(Slot {
            name: name.to_string(),
            end_time,
            state: Mutex::new(State::default()),
        })
    }
    /// The worker starts.
    pub fn start(&self) {
        if let Ok(mut s) = self.state.lock() {
            s.started = Some(Instant::now());
        }
    }
    /// After a step.
    pub fn update(&self, time: f64, steps: u64) {
        if let Ok(mut s) = self.state.lock() {
            s.time = time;
            s.steps = steps;
        }
    }
    /// The worker failed (its error is reported by the caller).
    pub fn fail(&self) {
        if let Ok(mut s) = self.state.lock() {
            s.failed = true;
        }
    }
    /// The worker is done (or failed).
    pub fn finish(&self) {
        if let Ok(mut s) = self.state.lock() {
            s.finished = Some(Instant::now());
        }
    }
    fn get(&self) -> State {
        self.state.lock().map(|s| *s).unwrap_or_default()
    }
}

/// Formats a duration as `1h02m`, `3m05s` or `12s`.
pub fn hms(secs: f64) -> String {
    if !secs.is_finite() || secs < 0.0 {
        return "?".into();
    }
    let s = secs.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

fn frac(st: &State, end: f64) -> f64 {
    (st.time / end).clamp(0.0, 1.0)
}

fn rate(st: &State, now: Instant) -> f64 {
    match st.started {
        Some(t0) => {
            let el = st.finished.unwrap_or(now).duration_since(t0).as_secs_f64();
            if el > 0.0 {
                st.steps as f64 / el
            } else {
                0.0
            }
        }
        None => 0.0,
    }
}

fn eta(st: &State, end: f64, now: Instant) -> f64 {
    match st.started {
        Some(t0) if st.time > 0.0 => {
            let el = now.duration_since(t0).as_secs_f64();
            el * (end - st.time).max(0.0) / st.time
        }
        _ => f64::NAN,
    }
}

/// The one-line display of all slots.
fn terminal_line(slots: &[Arc<Slot>], t0: Instant, now: Instant) -> String {
    let states: Vec<State> = slots.iter().map(|s| s.get()).collect();
    if slots.len() == 1 {
        let (s, st) = (&slots[0], &states[0]);
        return format!(
            "{}: t = {:.4}/{:.4} s ({:3.0}%), {} steps, {:.1} steps/s, ETA {}",
            s.name,
            st.time,
            s.end_time,
            100.0 * frac(st, s.end_time),
            st.steps,
            rate(st, now),
            hms(eta(st, s.end_time, now))
        );
    }
    let done = states.iter().filter(|s| s.finished.is_some()).count();
    let total_sim: f64 = slots.iter().map(|s| s.end_time).sum();
    let done_sim: f64 = slots
        .iter()
        .zip(&states)
        .map(|(s, st)| st.time.min(s.end_time))
        .sum();
    let el = now.duration_since(t0).as_secs_f64();
    let eta = if done_sim > 0.0 {
        el * (total_sim - done_sim) / done_sim
    } else {
        f64::NAN
    };
    let rates: f64 = states
        .iter()
        .filter(|s| s.finished.is_none())
        .map(|s| rate(s, now))
        .sum();
    let mut line = format!("{done}/{} done", slots.len());
    for (s, st) in slots.iter().zip(&states) {
        if st.started.is_some() && st.finished.is_none() {
            line.push_str(&format!(
                " | {} t = {:.3} s {:.0}%",
                s.name,
                st.time,
                100.0 * frac(st, s.end_time)
            ));
        }
    }
    line.push_str(&format!(" | {rates:.1} steps/s | ETA {}", hms(eta)));
    line
}

/// Shows the progress of `slots` until `finished()` is true.
pub fn watch(slots: &[Arc<Slot>], mode: Mode, finished: impl Fn() -> bool) {
    let t0 = Instant::now();
    let mut printed = vec![0u32; slots.len()];
    let mut done_printed = vec![false; slots.len()];
    let mut last_line = vec![t0; slots.len()];
    let mut last_draw = Instant::now() - Duration::from_secs(1);
    let mut width = 0usize;
    let mut err = std::io::stderr();
    loop {
        let fin = finished();
        let now = Instant::now();
        match mode {
            Mode::Quiet => {}
            Mode::Terminal => {
                if fin || now.duration_since(last_draw) >= Duration::from_millis(250) {
                    let line = terminal_line(slots, t0, now);
                    let pad = width.saturating_sub(line.chars().count());
                    let _ = write!(err, "\r{line}{}", " ".repeat(pad));
                    let _ = err.flush();
                    width = line.chars().count();
                    last_draw = now;
                }
            }
            Mode::Lines => {
                for (k, s) in slots.iter().enumerate() {
                    let st = s.get();
                    let decile = (10.0 * frac(&st, s.end_time)).floor() as u32;
                    if st.finished.is_some() {
                        if !done_printed[k] {
                            let el = st.started.map(|t| {
                                st.finished.unwrap_or(now).duration_since(t).as_secs_f64()
                            });
                            let _ = writeln!(
                                err,
                                "{}: {}, t = {:.4} s, {} steps in {}",
                                s.name,
                                if st.failed { "failed" } else { "finished" },
                                st.time,
                                st.steps,
                                hms(el.unwrap_or(0.0))
                            );
                            done_printed[k] = true;
                        }
                    } else if st.started.is_some()
                        && ((decile > printed[k] && decile < 10)
                            || now.duration_since(last_line[k]) >= LINE_EVERY)
                    {
                        printed[k] = printed[k].max(decile.min(9));
                        last_line[k] = now;
                        let _ = writeln!(
                            err,
                            "{}: t = {:.4}/{:.4} s ({:.0}%), {} steps, {:.1} steps/s, ETA {}",
                            s.name,
                            st.time,
                            s.end_time,
                            100.0 * frac(&st, s.end_time),
                            st.steps,
                            rate(&st, now),
                            hms(eta(&st, s.end_time, now))
                        );
                    }
                }
            }
        }
        if fin {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    if mode == Mode::Terminal {
        // Clear the line, so that the report starts at column 0.
        let _ = write!(err, "\r{}\r", " ".repeat(width));
        let _ = err.flush();
    }
}
