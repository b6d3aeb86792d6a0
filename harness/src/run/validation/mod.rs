//! Validation runs beyond the paper (issue 6): the dam break against Martin
//! & Moyce (1952), still water against `rho g h`, and generic-capacity runs
//! of the plate and the block for `harness converge` and `harness
//! validate`. Every run here is generic over the solver's capacity (see
//! [`crate::sizes`]), single-threaded and deterministic; several run at once
//! through [`run_tasks`].

use crate::casefile::BlockAnalysis;
use crate::error::HarnessError;
use crate::output::progress::Slot;
use crate::output::snapshot::FrameLog;
use crate::run::pipeline::{run_case, End, Probe, Step};
pub use crate::run::time_loop::{RunStats, Snapshots, FLUID_LOST_WARNING, MAX_STEPS};
use crate::run::tracker::{BlockTracker, WindowEnd};
use mps_core::cases::{BlockCase, Built, DamBreakCase, HydrostaticCase, PlateCase};
use mps_core::{Kind, Solver};

// ---------------------------------------------------------------- dam break

// -------------------------------------------------------------- still water

// -------------------------------------------------------------------- plate

/// The plate's state when the overall gauge maximum last rose.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatePeak {
    /// Time (s).
    pub time: f32,
    /// Step.
    pub step: u32,
    /// Gauge that set it.
    pub gauge: usize,
    /// The overall maximum (Pa).
    pub pressure: f32,
    /// Every gauge's value at that step (Pa).
    pub gauge_values: Vec<f32>,
    /// Pressure of every plate particle at that step, body order
    /// `k = ky nx + kx` (Pa).
    pub body: Vec<f32>,
    /// Plate particles along its length.
    pub nx: usize,
    /// Plate particles across it.
    pub ny: usize,
}

/// One step of a plate run's history.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateSample {
    /// Time at the end of the step (s).
    pub time: f64,
    /// The step (s).
    pub dt: f64,
    /// Point reading of each gauge (Pa).
    pub gauges: Vec<f64>,
    /// Face average of each gauge's transducer, before its low-pass (Pa).
    pub faces: Vec<f64>,
    /// Vertical pressure force of the water on the plate (N/m).
    pub force: f64,
    /// Energy state and work so far (J/m).
    pub energy: mps_core::Energy,
}

/// A plate run.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateRun {
    /// The case.
    pub case: PlateCase,
    /// `0.5 rho U^2` (Pa).
    pub q: f64,
    /// Per gauge: body-frame x (m), running maximum (Pa), its time (s).
    pub gauges: Vec<(f32, f32, f32)>,
    /// Per gauge: largest transducer reading (Pa) and its time (s).
    pub readings: Vec<(f32, f32)>,
    /// State at the overall peak.
    pub peak: Option<PlatePeak>,
    /// Every step (the initial state first).
    pub history: Vec<PlateSample>,
    /// Run statistics.
    pub stats: RunStats,
}

impl PlateRun {
    /// The overall Cp: the largest transducer reading over `0.5 rho U^2`.
    pub fn cp(&self) -> f64 {
        self.readings.iter().map(|g| g.0 as f64).fold(0.0, f64::max) / self.q
    }
    /// The largest transducer reading over `0.5 rho U^2` had the low-pass
    /// time constant been `tau` (s) instead of the case's: the same face
    /// averages through the gauge's own filter ([`mps_core::gauge::low_pass`],
    /// in f32), so that the case's `tau` gives [`PlateRun::cp`] bit for bit.
    pub fn cp_with_tau(&self, tau: f64) -> f64 {
        let ng = self.gauges.len();
        let mut y = vec![0.0f32; ng];
        let mut best = 0.0f32;
        for h in self.history.iter().skip(1) {
            for (k, f) in h.faces.iter().enumerate().take(ng) {
                y[k] = mps_core::gauge::low_pass(y[k], *f as f32, h.dt as f32, tau as f32);
                best = best.max(y[k]);
            }
        }
        best as f64 / self.q
    }
    /// The largest raw one-particle gauge peak over `0.5 rho U^2`.
    pub fn raw_cp(&self) -> f64 {
        self.gauges.iter().map(|g| g.1 as f64).fold(0.0, f64::max) / self.q
    }
    /// Start of the impact (s): the start of the first step whose plate
    /// force exceeds 5 % of its largest value.
    pub fn contact_time(&self) -> f64 {
        let fmax = self.history.iter().map(|h| h.force).fold(0.0, f64::max);
        self.history
            .iter()
            .find(|h| fmax > 0.0 && h.force > 0.05 * fmax)
            .map(|h| h.time - h.dt)
            .unwrap_or(f64::NAN)
    }
    /// Pressure impulse over `window` (s) from the contact: `integral p dt`
    /// at each gauge (Pa s) and `integral F dt` on the plate (N s/m).
    pub fn impulse(&self, window: f64) -> (Vec<f64>, f64) {
        let t0 = self.contact_time();
        let ng = self.gauges.len();
        let (mut g, mut f) = (vec![0.0f64; ng], 0.0f64);
        for h in &self.history {
            if h.time - h.dt >= t0 - 1e-12 && h.time <= t0 + window + 1e-12 {
                for (k, v) in h.gauges.iter().enumerate() {
                    g[k] += v * h.dt;
                }
                f += h.force * h.dt;
            }
        }
        (g, f)
    }
    /// `integral p dt` of each gauge's face average (the transducer's input,
    /// before its low-pass) over `[t0, t1]` (s), steps cut at the ends (Pa s).
    pub fn face_impulse(&self, t0: f64, t1: f64) -> Vec<f64> {
        let ng = self.gauges.len();
        let mut g = vec![0.0f64; ng];
        for h in self.history.iter().skip(1) {
            let (a, b) = (h.time - h.dt, h.time);
            let overlap = b.min(t1) - a.max(t0);
            if overlap > 0.0 {
                for (k, v) in h.faces.iter().enumerate().take(ng) {
                    g[k] += v * overlap;
                }
            }
        }
        g
    }
    /// Largest transducer reading of each gauge over `0.5 rho U^2`.
    pub fn gauge_cps(&self) -> Vec<f64> {
        self.readings.iter().map(|r| r.0 as f64 / self.q).collect()
    }
    /// Largest energy created over the run (J/m), see
    /// [`mps_core::Energy::excess_over`], and its time (s).
    pub fn energy_excess(&self) -> (f64, f64) {
        let Some(e0) = self.history.first().map(|h| h.energy) else {
            return (f64::NAN, f64::NAN);
        };
        self.history
            .iter()
            .map(|h| (h.energy.excess_over(&e0), h.time))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |a, b| if b.0 > a.0 { b } else { a },
            )
    }
    /// Work done on the water by the forced plate over the run (J/m).
    pub fn forced_work(&self) -> f64 {
        match (self.history.first(), self.history.last()) {
            (Some(s), Some(e)) => e.energy.work.forced - s.energy.work.forced,
            _ => 0.0,
        }
    }
    /// Time of the overall peak (s).
    pub fn t_peak(&self) -> f64 {
        self.peak
            .as_ref()
            .map(|p| p.time as f64)
            .unwrap_or(f64::NAN)
    }
}

/// The plate's probe: the history of gauges, force and energy, and the
/// body's pressures when the overall gauge maximum last rose.
struct PlateProbe {
    case: PlateCase,
    best: f32,
    peak: Option<PlatePeak>,
    history: Vec<PlateSample>,
}

impl PlateProbe {
    fn sample<const N: usize, const M: usize>(
        s: &Solver<N, M>,
        built: &Built,
        time: f64,
        dt: f64,
    ) -> PlateSample {
        PlateSample {
            time,
            dt,
            gauges: s.gauges().iter().map(|g| g.value as f64).collect(),
            faces: s.gauges().iter().map(|g| g.face_value as f64).collect(),
            force: s.bodies()[built.body].fy as f64,
            energy: s.energy(),
        }
    }
}

impl Probe for PlateProbe {
    type Output = PlateRun;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        self.history.push(Self::sample(s, built, 0.0, 0.0));
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let (s, r) = (step.solver, step.report);
        self.history
            .push(Self::sample(s, step.built, r.time as f64, r.dt as f64));
        let mut which = usize::MAX;
        for (k, g) in s.gauges().iter().enumerate() {
            if g.max > self.best {
                self.best = g.max;
                which = k;
            }
        }
        if which == usize::MAX {
            return;
        }
        let b = s.bodies()[step.built.body];
        let p = s.particles();
        self.peak = Some(PlatePeak {
            time: s.time(),
            step: s.steps(),
            gauge: which,
            pressure: self.best,
            gauge_values: s.gauges().iter().map(|g| g.value).collect(),
            body: p.p[b.start..b.start + b.count].to_vec(),
            nx: b.spec.nx as usize,
            ny: b.spec.ny as usize,
        });
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<PlateRun, HarnessError> {
        let s = end.solver;
        let gauges = s
            .gauges()
            .iter()
            .map(|g| (g.local_x, g.max, g.t_max))
            .collect();
        let readings = s
            .gauges()
            .iter()
            .map(|g| (g.reading_max, g.reading_t_max))
            .collect();
        let case = self.case;
        let q = 0.5 * case.config.physics.rho as f64 * (case.velocity as f64).powi(2);
        Ok(PlateRun {
            case,
            q,
            gauges,
            readings,
            peak: self.peak,
            history: self.history,
            stats: end.stats,
        })
    }
}

/// Runs a plate case (large-stack thread), without VTK output.
pub fn run_plate(
    case: PlateCase,
    end: f64,
    name: &str,
    slot: &Slot,
) -> Result<PlateRun, HarnessError> {
    let probe = PlateProbe {
        case,
        best: 0.0,
        peak: None,
        history: Vec::new(),
    };
    run_case(&case, probe, name, end, slot, None)
}

/// Left-right mirror asymmetry of the plate at its peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Symmetry {
    /// The overall peak (Pa), the reference of the relative figures.
    pub peak: f64,
    /// Time of the peak (s).
    pub time: f64,
    /// Largest `|P_k - P_mirror(k)|` over all plate particles (Pa).
    pub max_pair: f64,
    /// Its particle pair (body indices).
    pub pair: (usize, usize),
    /// Largest difference over the bottom row only (Pa).
    pub max_bottom_pair: f64,
    /// `|gauge(-L) - gauge(+L)|` at the peak (Pa), if the gauges are mirrored.
    pub gauge_difference: Option<f64>,
    /// Bottom-row pressures at the peak, `(x along the plate (m), P)`.
    pub bottom_row: Vec<(f64, f64)>,
}

/// The mirror asymmetry at the peak: body particle `k = ky nx + kx` mirrors
/// `ky nx + (nx - 1 - kx)` (the plate at 0 degrees is symmetric about its centre).
pub fn symmetry(run: &PlateRun) -> Option<Symmetry> {
    let p = run.peak.as_ref()?;
    let (nx, ny) = (p.nx, p.ny);
    let l0 = run.case.config.kernel.l0 as f64;
    let (mut max_pair, mut pair, mut max_bottom) = (0.0f64, (0usize, nx.saturating_sub(1)), 0.0f64);
    for ky in 0..ny {
        for kx in 0..nx / 2 {
            let (a, b) = (ky * nx + kx, ky * nx + (nx - 1 - kx));
            let d = (p.body[a] as f64 - p.body[b] as f64).abs();
            if d > max_pair {
                max_pair = d;
                pair = (a, b);
            }
            if ky == 0 {
                max_bottom = max_bottom.max(d);
            }
        }
    }
    let xs: Vec<f32> = run.gauges.iter().map(|g| g.0).collect();
    let mut gauge_difference = None;
    for (i, xi) in xs.iter().enumerate() {
        if *xi < 0.0 {
            if let Some(j) = xs.iter().position(|xj| (xj + xi).abs() < 1e-7) {
                let d = (p.gauge_values[i] as f64 - p.gauge_values[j] as f64).abs();
                gauge_difference = Some(gauge_difference.map_or(d, |g: f64| g.max(d)));
            }
        }
    }
    let hx = (nx as f64 - 1.0) * 0.5;
    let bottom_row = (0..nx)
        .map(|kx| ((kx as f64 - hx) * l0, p.body[kx] as f64))
        .collect();
    Some(Symmetry {
        peak: p.pressure as f64,
        time: p.time as f64,
        max_pair,
        pair,
        max_bottom_pair: max_bottom,
        gauge_difference,
        bottom_row,
    })
}

// -------------------------------------------------------------------- block

// Parallel runs live in `crate::run::pool`; re-exported for the callers of this module.
pub use crate::run::pool::{run_tasks, Task, TaskFn};

mod block;
mod dam_break;
mod hydrostatic;

pub use block::*;
pub use dam_break::*;
pub use hydrostatic::*;

#[cfg(test)]
mod tests {
    use super::*;
    /// The re-filtered transducer reading at the case's own time constant
    /// is the reading the core reported, and no bandwidth reads more than
    /// the unfiltered face average: a plate of the paper's size touching a
    /// shallow pool, 3 ms.
    #[test]
    fn refiltered_transducer_matches_the_core() {
        let mut c = PlateCase::paper(4.0);
        c.fluid_nx = 80;
        c.fluid_ny = 12;
        c.tank.inner_width = 80;
        c.tank.side_height = 20;
        c.gap = 0.0005;
        let r = std::thread::Builder::new()
            .stack_size(crate::run::job::SOLVER_STACK)
            .spawn(move || {
                let slot = crate::output::progress::Slot::new("refilter", 0.003);
                run_plate(c, 0.003, "refilter", &slot).unwrap()
            })
            .unwrap()
            .join()
            .unwrap();
        let (cp, again) = (r.cp(), r.cp_with_tau(c.sensor_tau as f64));
        assert!(cp > 1.0, "the plate never loaded its gauges: Cp {cp}");
        assert_eq!(again, cp, "the refiltered peak against the core's gauge");
        let raw = r.cp_with_tau(0.0);
        for tau in [5.0e-5, 2.0e-4, 5.0e-4] {
            assert!(r.cp_with_tau(tau) <= raw * (1.0 + 1e-6), "tau {tau}");
        }
    }
}
