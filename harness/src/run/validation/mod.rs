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

/// The plate's probe of `validate` and `converge`: its [`PlateRecord`] alone.
struct PlateProbe(PlateRecord);

impl Probe for PlateProbe {
    type Output = PlateRun;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        self.0.start(s, built, s.energy());
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let s = step.solver;
        self.0.after_step(s, step.built, &step.report, s.energy());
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

// Parallel runs live in `crate::run::pool`; re-exported for the callers of this module.
pub use crate::run::pool::{run_tasks, Task, TaskFn};

mod block;
mod dam_break;
mod hydrostatic;

pub use block::*;
pub use dam_break::*;
pub use hydrostatic::*;
