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
