//! The harness's one time loop: steps a solver to an end time (the last
//! two steps share what is left, [`end_cap`]), with the run-time checks every run shares (fluid
//! lost from the domain, a step too small to finish) and the VTK snapshots.
//! Every run steps through `step_loop`, by way of [`crate::run::pipeline`].

use crate::error::HarnessError;
use crate::output::progress::Slot;
use crate::output::vtk;
use crate::output::write_file;
use mps_core::cases::Counts;
use mps_core::{Kind, Phase, Solver, StepReport};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The bound on the next step when the run's end is `left` seconds away
/// and the solver's own next step is `next`: `left` when one step ends
/// the run or when two or more steps remain, half of `left` when it is
/// more than one step and less than two. The last two steps then share
/// what is left, each at least half a step, instead of the last being a
/// sliver: a step cut to a sliver of the one before raises its pressure
/// about as `1 / dt` (the divergence source is divided by the step;
/// measured on the 8 deg plate, a last step of 7.6 us after 53 us read the
/// centre gauge's raw Cp at 206 against 47 a step earlier,
/// docs/impact-physics.md).
pub fn end_cap(left: f32, next: f32) -> f32 {
    if next > 0.0 && left > next && left < 2.0 * next {
        0.5 * left
    } else {
        left
    }
}

/// The fraction of the fluid whose loss from the domain is warned about
/// (all of it is an error).
pub const FLUID_LOST_WARNING: f64 = 0.05;

/// The most steps a run may take (the paper's cases take a few thousand):
/// a step that would need more is an error, not a run that looks hung.
pub const MAX_STEPS: u64 = 10_000_000;

/// The distance from `x` to the next f32 above it.
fn ulp(x: f32) -> f32 {
    let a = x.abs();
    if a.is_finite() {
        f32::from_bits(a.to_bits() + 1) - a
    } else {
        0.0
    }
}

/// What every run reports about itself.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    /// Steps taken.
    pub steps: u32,
    /// Simulated time reached (s).
    pub time: f32,
    /// Wall time of the time loop (s).
    pub wall_seconds: f64,
    /// PPE solves that missed the tolerance.
    pub unconverged: u32,
    /// Most PPE iterations of one step.
    pub max_iterations: u32,
    /// Fluid particles that left the domain.
    pub out_of_domain: u32,
    /// More than [`FLUID_LOST_WARNING`] of the fluid left the domain (a
    /// warning was printed; the summary carries the flag).
    pub fluid_lost: bool,
    /// Particle counts.
    pub counts: Counts,
    /// The compiled capacity used (particles) and its alias.
    pub capacity: (usize, &'static str),
    /// VTK snapshots written (0 without [`Snapshots`]).
    pub snapshots: usize,
    /// The health verdict ([`crate::run::health`]).
    pub health: crate::run::health::Verdict,
}

/// VTK snapshots of a run: folder and interval (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshots {
    /// Output folder (the `.pvd` goes here, the `.vtu` files in `vtk/`).
    pub dir: PathBuf,
    /// Interval (s).
    pub interval: f64,
}

/// Writes VTK snapshot `k` of `s` under `out` and rewrites the `.pvd` index.
pub(crate) fn snapshot<const N: usize, const M: usize>(
    s: &Solver<N, M>,
    out: &Path,
    k: usize,
    entries: &mut Vec<(f64, String)>,
) -> Result<(), HarnessError> {
    let rel = format!("vtk/particles_{k:05}.vtu");
    let (text, _) = vtk::vtu(s);
    write_file(&out.join(&rel), text.as_bytes())?;
    entries.push((s.time() as f64, rel));
    // Rewritten after each snapshot, so that it always lists complete files.
    write_file(&out.join("particles.pvd"), vtk::pvd(entries).as_bytes())
}

fn capacity_of<const N: usize>() -> (usize, &'static str) {
    crate::sizes::SIZES
        .iter()
        .copied()
        .find(|(n, _)| *n == N)
        .unwrap_or((N, "Solver"))
}

/// Steps `s` to `end` (s), calling `mark(phase)` as each phase of a step
/// ends ([`Solver::step_within_observed`]; the bench times the phases with
/// it) and `each` with the solver and the step's report after every step;
/// writes VTK snapshots when asked (one at the start, one per `interval`,
/// one at the end). The one time loop of the harness: every run steps
/// through it ([`crate::run::pipeline`]).
pub(crate) fn step_loop<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    name: &str,
    end: f64,
    slot: &Slot,
    snaps: Option<&Snapshots>,
    allow_unhealthy: bool,
    mut mark: impl FnMut(Phase),
    mut each: impl FnMut(&Solver<N, M>, StepReport),
) -> Result<RunStats, HarnessError> {
    let mut health = crate::run::health::Monitor::of(s);
    let mut entries: Vec<(f64, String)> = Vec::new();
    let snap = |s: &Solver<N, M>, entries: &mut Vec<(f64, String)>| -> Result<(), HarnessError> {
        match snaps {
            Some(sn) => snapshot(s, &sn.dir, entries.len(), entries),
            None => Ok(()),
        }
    };
    if let Some(sn) = snaps {
        let d = sn.dir.join("vtk");
        std::fs::create_dir_all(&d)
            .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", d.display())))?;
    }
    snap(s, &mut entries)?;
    let mut next_k = 1usize;
    let (mut unconverged, mut max_it, mut last_snap) = (0u32, 0u32, 0u32);
    let fluid0 = s.count(Kind::Fluid);
    let mut warned = false;
    // The run ends within a few f32 ulps of `end`: the last steps are cut
    // to the time left, and a remainder the clock cannot register is none.
    let close = 4.0 * ulp(end as f32) as f64;
    slot.start();
    let t0 = Instant::now();
    let failed = |s: &Solver<N, M>, e: mps_core::Error| {
        HarnessError::runtime(format!(
            "{name}: the solver failed at t = {} s: {e}",
            s.time()
        ))
    };
    while end - (s.time() as f64) > close {
        let left = (end - s.time() as f64) as f32;
        // The solver's next step is never above `dt_max`: farther from the
        // end than two of those, the bound is `left` whatever that step is,
        // and the step loop pays for no look-ahead.
        let next = if left < 2.0 * s.config().time.dt_max {
            s.next_dt().map_err(|e| failed(s, e))?
        } else {
            f32::INFINITY
        };
        let cap = end_cap(left, next);
        let r = s
            .step_within_observed(cap, &mut mark)
            .map_err(|e| failed(s, e))?;
        if !r.converged {
            unconverged += 1;
        }
        max_it = max_it.max(r.iterations);
        // At this step, the run would take more than MAX_STEPS: it would
        // look hung. Said at once, with the inputs that set the step.
        let need = s.steps() as f64 + (end - s.time() as f64).max(0.0) / r.dt as f64;
        if need > MAX_STEPS as f64 {
            return Err(HarnessError::runtime(format!(
                "{name}: the time step {:.3e} s at t = {:.6e} s would take {need:.3e} steps to reach {end} s (limit {MAX_STEPS}); the step is set by dt_max_s, courant, body_courant and viscosity_m2_s (0.2 l0^2/nu)",
                r.dt,
                s.time()
            )));
        }
        // A blow-up ends the run (unless the case file keeps it going).
        let clipped = (r.dt as f64) >= cap as f64 * (1.0 - 1e-6);
        if let Some(why) = health.check(s, &r, clipped) {
            if !allow_unhealthy {
                return Err(HarnessError::runtime(format!(
                    "{name}: unhealthy run, stopped: {why} (set [output] allow_unhealthy = true in the case file to keep going)"
                )));
            }
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr(),
                "harness: warning: {name}: unhealthy run, kept going ([output] allow_unhealthy): {why}"
            );
        }
        let lost = r.out_of_domain as usize;
        if fluid0 > 0 && lost >= fluid0 {
            return Err(HarnessError::runtime(format!(
                "{name}: all {fluid0} fluid particles have left the domain by t = {} s (step {}); nothing is left to measure",
                s.time(),
                s.steps()
            )));
        }
        if !warned && fluid0 > 0 && lost as f64 > FLUID_LOST_WARNING * fluid0 as f64 {
            warned = true;
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr(),
                "harness: warning: {name}: {lost} of {fluid0} fluid particles ({:.1} %) have left the domain by t = {} s",
                100.0 * lost as f64 / fluid0 as f64,
                s.time()
            );
        }
        each(s, r);
        let t = s.time() as f64;
        if let Some(sn) = snaps {
            if t + 1e-9 >= next_k as f64 * sn.interval {
                snap(s, &mut entries)?;
                last_snap = s.steps();
                next_k = (t / sn.interval + 1e-9).floor() as usize + 1;
            }
        }
        slot.update(t, s.steps() as u64);
    }
    if snaps.is_some() && last_snap != s.steps() {
        snap(s, &mut entries)?;
    }
    let wall = t0.elapsed().as_secs_f64();
    slot.finish();
    Ok(RunStats {
        steps: s.steps(),
        time: s.time(),
        wall_seconds: wall,
        unconverged,
        max_iterations: max_it,
        out_of_domain: s.last_report().out_of_domain,
        fluid_lost: warned,
        counts: Counts::of(s),
        capacity: capacity_of::<N>(),
        snapshots: entries.len(),
        health: health.verdict,
    })
}
