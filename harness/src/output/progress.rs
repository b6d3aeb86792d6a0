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
    /// Two anchors `(wall instant, simulated time, steps)` of the recent
    /// window: the rate and the ETA are measured from the older one, which
    /// moves up every [`WINDOW`], so they follow the step rate of the last
    /// 10 to 20 s (after an impact it drops several-fold).
    anchors: [Option<(Instant, f64, u64)>; 2],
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
            let now = Instant::now();
            s.started = Some(now);
            s.anchors = [Some((now, 0.0, 0)), Some((now, 0.0, 0))];
        }
    }
    /// After a step.
    pub fn update(&self, time: f64, steps: u64) {
        if let Ok(mut s) = self.state.lock() {
            s.time = time;
            s.steps = steps;
            let now = Instant::now();
            if let Some((t1, ..)) = s.anchors[1] {
                if now.duration_since(t1) >= WINDOW {
                    s.anchors = [s.anchors[1], Some((now, time, steps))];
                }
            }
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

/// How far back the recent rate reaches (between one and two of these).
const WINDOW: std::time::Duration = std::time::Duration::from_secs(10);

/// Steps per second over the recent window (the whole run once finished).
fn rate(st: &State, now: Instant) -> f64 {
    let (from, steps0) = match (st.finished, st.started, st.anchors[0]) {
        (Some(_), Some(t0), _) => (t0, 0),
        (None, _, Some((t, _, n))) => (t, n),
        _ => return 0.0,
    };
    let el = st
        .finished
        .unwrap_or(now)
        .duration_since(from)
        .as_secs_f64();
    if el > 0.0 {
        (st.steps - steps0.min(st.steps)) as f64 / el
    } else {
        0.0
    }
}

/// Wall time left (s): the simulated time left at the recent rate of
/// simulated time per wall second (the step rate times the recent step).
fn eta(st: &State, end: f64, now: Instant) -> f64 {
    match st.anchors[0] {
        Some((t, sim0, _)) => eta_from(
            now.duration_since(t).as_secs_f64(),
            st.time - sim0,
            end - st.time,
        ),
        None => f64::NAN,
    }
}

/// `left` simulated seconds at `done_sim` simulated seconds per `wall` s.
fn eta_from(wall: f64, done_sim: f64, left: f64) -> f64 {
    if done_sim > 0.0 && wall > 0.0 {
        wall * left.max(0.0) / done_sim
    } else {
        f64::NAN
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// After an impact the run slows down: the ETA follows the rate of the
    /// last window, not the average since the start.
    #[test]
    fn the_eta_follows_the_recent_rate() {
        let now = Instant::now();
        let ago = |s: u64| now.checked_sub(Duration::from_secs(s)).unwrap();
        let st = State {
            time: 0.11,
            steps: 1500,
            // 0.10 s simulated in the first 85 s, then 0.01 s in the last 15 s.
            anchors: [Some((ago(15), 0.10, 1000)), Some((ago(5), 0.105, 1300))],
            started: Some(ago(100)),
            ..State::default()
        };
        let e = eta(&st, 0.15, now);
        assert!((e - 60.0).abs() < 0.5, "ETA {e} s (recent rate: 60 s)");
        // The average since the start would say 36 s.
        assert!((eta_from(100.0, 0.11, 0.04) - 36.36).abs() < 0.01);
        let r = rate(&st, now);
        assert!((r - 500.0 / 15.0).abs() < 0.1, "rate {r}");
        // Finished: the whole run's rate.
        let done = State {
            finished: Some(now),
            ..st
        };
        assert!((rate(&done, now) - 15.0).abs() < 0.01);
        assert!(eta_from(0.0, 0.0, 1.0).is_nan());
    }
}
