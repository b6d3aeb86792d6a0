//! The one run pipeline: a case is built into a solver of the smallest
//! compiled capacity that holds it ([`prepare`]), then stepped through the
//! one time loop ([`crate::run::time_loop`]) while a [`Probe`] watches
//! every step and turns the run into its result. Every run of the harness
//! goes through here: `plate`, `block`, `run`, `sweep` ([`crate::run::job`]),
//! the dam break, still water, `converge` and `validate`
//! ([`crate::run::validation`]).
//!
//! Building and running are two steps so that a command can build every
//! case (and report a bad one) before it creates any output folder.

use crate::error::HarnessError;
use crate::output::progress::Slot;
use crate::run::time_loop::{step_loop, RunStats, Snapshots};
use crate::sizes::{LARGEST, MIDDLE};
use mps_core::cases::{
    build_block, build_dam_break, build_hydrostatic, build_plate, build_wedge, BlockCase, Built,
    DamBreakCase, HydrostaticCase, PlateCase, WedgeCase,
};
use mps_core::{Phase, Solver, StepReport, BLOCK_PARTICLES, ENTRIES_PER_PARTICLE, PLATE_PARTICLES};

/// A case the core can build: its particle need and its builder.
pub trait Layout {
    /// Particles the layout needs (picks the capacity).
    fn need(&self) -> u64;
    /// Builds the case into `s` (which is reset).
    fn build<const N: usize, const M: usize>(
        &self,
        s: &mut Solver<N, M>,
    ) -> Result<Built, mps_core::Error>;
}

/// A case without a body: [`Built::body`] is `usize::MAX`.
fn no_body(counts: mps_core::cases::Counts) -> Built {
    Built {
        counts,
        body: usize::MAX,
        gauges: 0,
    }
}

/// `Layout` of a core case: its `need()` and its builder, whose result
/// `$to_built` makes a [`Built`].
macro_rules! layout {
    ($case:ty, $build:ident, $to_built:expr) => {
        impl Layout for $case {
            fn need(&self) -> u64 {
                <$case>::need(self).total()
            }
            fn build<const N: usize, const M: usize>(
                &self,
                s: &mut Solver<N, M>,
            ) -> Result<Built, mps_core::Error> {
                $build(s, self).map($to_built)
            }
        }
    };
}

layout!(PlateCase, build_plate, |b| b);
layout!(BlockCase, build_block, |b| b);
layout!(DamBreakCase, build_dam_break, no_body);
layout!(HydrostaticCase, build_hydrostatic, no_body);
layout!(WedgeCase, build_wedge, |b| b);

/// What a probe is shown after a step.
pub struct Step<'a, const N: usize, const M: usize> {
    /// The solver, after the step.
    pub solver: &'a Solver<N, M>,
    /// The builder's result.
    pub built: &'a Built,
    /// The step's report.
    pub report: StepReport,
}

/// What a probe is shown at the end, to make the run's result of.
pub struct End<'a, const N: usize, const M: usize> {
    /// The solver, after the last step.
    pub solver: &'a Solver<N, M>,
    /// The builder's result.
    pub built: &'a Built,
    /// What the time loop measured.
    pub stats: RunStats,
}

/// What watches a run: called at the start, after every step, and at the
/// end, where it makes the run's result.
pub trait Probe {
    /// The run's result.
    type Output;
    /// Before the first step.
    fn start<const N: usize, const M: usize>(&mut self, _s: &Solver<N, M>, _built: &Built) {}
    /// After every step.
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>);
    /// After the last step.
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<Self::Output, HarnessError>;
}

/// What watches a run besides its probe.
pub struct RunOptions<'a> {
    /// VTK snapshots, if any.
    pub snaps: Option<&'a Snapshots>,
    /// Keep an unhealthy run going (it is still reported unhealthy).
    pub allow_unhealthy: bool,
    /// Called as each phase of a step ends (the bench times the phases).
    pub mark: &'a mut dyn FnMut(Phase),
}

/// A built solver (of any compiled capacity), ready to be run with a `P`.
pub trait Ready<P: Probe>: Send {
    /// The builder's result.
    fn built(&self) -> &Built;
    /// Steps to `end` (s) with `probe` watching, as `opts` asks.
    fn run(
        self: Box<Self>,
        probe: P,
        name: &str,
        end: f64,
        slot: &Slot,
        opts: RunOptions,
    ) -> Result<P::Output, HarnessError>;
}

struct Solved<const N: usize, const M: usize> {
    solver: Box<Solver<N, M>>,
    built: Built,
}

impl<P: Probe, const N: usize, const M: usize> Ready<P> for Solved<N, M> {
    fn built(&self) -> &Built {
        &self.built
    }
    fn run(
        self: Box<Self>,
        mut probe: P,
        name: &str,
        end: f64,
        slot: &Slot,
        opts: RunOptions,
    ) -> Result<P::Output, HarnessError> {
        let Solved { mut solver, built } = *self;
        probe.start(&solver, &built);
        let stats = step_loop(
            &mut solver,
            name,
            end,
            slot,
            opts.snaps,
            opts.allow_unhealthy,
            opts.mark,
            |solver, report| {
                probe.after_step(Step {
                    solver,
                    built: &built,
                    report,
                })
            },
        )?;
        probe.finish(End {
            solver: &solver,
            built: &built,
            stats,
        })
    }
}

/// Builds `case` into a solver of capacity `N` particles and `M` matrix
/// entries (the bench picks its capacities itself: `M = 0` is matrix-free).
pub fn prepare_on<P: Probe, const N: usize, const M: usize>(
    case: &impl Layout,
) -> Result<Box<dyn Ready<P>>, mps_core::Error> {
    let mut solver: Box<Solver<N, M>> = Box::new(Solver::new());
    let built = case.build(&mut solver)?;
    Ok(Box::new(Solved { solver, built }))
}

/// Builds `case` into the smallest compiled capacity that holds it
/// ([`crate::sizes::SIZES`]; a larger need falls to the largest, whose
/// builder reports the capacity error). Needs a large stack
/// ([`crate::run::pool::SOLVER_STACK`]).
pub fn prepare<P: Probe>(case: &impl Layout) -> Result<Box<dyn Ready<P>>, mps_core::Error> {
    const B: usize = BLOCK_PARTICLES;
    const P_: usize = PLATE_PARTICLES;
    const E: usize = ENTRIES_PER_PARTICLE;
    let need = case.need();
    if need <= B as u64 {
        prepare_on::<P, B, { B * E }>(case)
    } else if need <= P_ as u64 {
        prepare_on::<P, P_, { P_ * E }>(case)
    } else if need <= MIDDLE as u64 {
        prepare_on::<P, MIDDLE, { MIDDLE * E }>(case)
    } else {
        prepare_on::<P, LARGEST, { LARGEST * E }>(case)
    }
}

/// Builds and runs `case` with `probe` (on a large-stack thread); a
/// builder's error is a run-time error named `name`. An unhealthy run is an
/// error (see [`crate::run::health`]): the validation runs never keep one
/// going.
pub fn run_case<P: Probe>(
    case: &impl Layout,
    probe: P,
    name: &str,
    end: f64,
    slot: &Slot,
    snaps: Option<&Snapshots>,
) -> Result<P::Output, HarnessError> {
    let ready = prepare::<P>(case).map_err(|e| HarnessError::runtime(format!("{name}: {e}")))?;
    let opts = RunOptions {
        snaps,
        allow_unhealthy: false,
        mark: &mut |_| {},
    };
    ready.run(probe, name, end, slot, opts)
}
