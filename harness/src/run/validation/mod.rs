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
use crate::run::plate::PlateRecord;
pub use crate::run::plate::{PlatePeak, PlateRun, PlateSample};
pub use crate::run::time_loop::{RunStats, Snapshots, FLUID_LOST_WARNING, MAX_STEPS};
use crate::run::tracker::{BlockTracker, WindowEnd};
use mps_core::cases::{BlockCase, Built, DamBreakCase, HydrostaticCase, PlateCase};
use mps_core::{Kind, Solver};

// ---------------------------------------------------------------- dam break

// -------------------------------------------------------------- still water

// -------------------------------------------------------------------- plate

/// The plate's probe of `validate` and `converge`: its [`PlateRecord`] alone.
struct PlateProbe(PlateRecord);

impl Probe for PlateProbe {
    type Output = PlateRun;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        self.0.start(s, built);
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        self.0.after_step(step.solver, step.built, &step.report);
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<PlateRun, HarnessError> {
        Ok(self.0.finish(end.solver, end.stats))
    }
}

/// Runs a plate case (large-stack thread), without VTK output.
pub fn run_plate(
    case: PlateCase,
    end: f64,
    name: &str,
    slot: &Slot,
) -> Result<PlateRun, HarnessError> {
    run_case(
        &case,
        PlateProbe(PlateRecord::new(case)),
        name,
        end,
        slot,
        None,
    )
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
