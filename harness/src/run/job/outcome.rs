//! What a run of `plate`, `block` or `sweep` reports: its outcome, gauge statistics, energy and the peak's capture.

use super::*;

/// Reading of one gauge at the end of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeStat {
    /// Position in the body frame, x (m).
    pub local_x: f32,
    /// Position in the body frame, y (m).
    pub local_y: f32,
    /// Running maximum (Pa).
    pub max: f32,
    /// Time of the maximum (s).
    pub t_max: f32,
    /// Step of the maximum.
    pub step_max: u32,
    /// Sensing face (m) and time constant (s) of the transducer reading.
    pub face: f32,
    /// Time constant of the transducer reading (s).
    pub tau: f32,
    /// Largest transducer reading (Pa).
    pub reading_max: f32,
    /// Time of the largest transducer reading (s).
    pub reading_t_max: f32,
}

/// The energy budget of a run (J/m), see [`mps_core::energy`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergySummary {
    /// At the start.
    pub initial: mps_core::Energy,
    /// At the end.
    pub last: mps_core::Energy,
    /// Largest `excess_over(initial)` over the steps: energy the scheme created.
    pub excess_max: f64,
    /// Time of that largest excess (s).
    pub excess_t: f32,
}

/// The fluid particle nearest the plate's bottom centre, captured when the
/// overall gauge maximum last rose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakCapture {
    /// Time (s).
    pub time: f32,
    /// Step.
    pub step: u32,
    /// The gauge whose reading set the maximum.
    pub gauge: usize,
    /// The maximum (Pa).
    pub pressure: f32,
    /// Index of the fluid particle.
    pub particle: usize,
    /// Its position (m).
    pub x: f32,
    /// Its position (m).
    pub y: f32,
    /// Its velocity (m/s).
    pub u: f32,
    /// Its velocity (m/s).
    pub v: f32,
    /// Its distance from the bottom centre (m).
    pub distance: f32,
    /// The bottom centre (m).
    pub centre: (f32, f32),
}

/// Plate results.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateOutcome {
    /// The plate's record (the case, Cp's reference pressure, the gauges'
    /// peaks and history): what `validate` and `converge` analyse too.
    pub run: Box<crate::run::plate::PlateRun>,
    /// The particle at the peak (None if no pressure ever rose above 0).
    pub peak: Option<PeakCapture>,
    /// Lowest point of the plate at the end, y (m).
    pub final_low_y: f32,
}

/// Final state of the block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FinalState {
    /// Top above the still-water level.
    Floats,
    /// Submerged, clear of the floor.
    Hangs,
    /// Bottom at the floor.
    HitsBottom,
}

impl FinalState {
    /// Words for reports.
    pub fn as_str(&self) -> &'static str {
        match self {
            FinalState::Floats => "floats",
            FinalState::Hangs => "hangs",
            FinalState::HitsBottom => "hits bottom",
        }
    }
}

/// Block results.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockOutcome {
    /// The case run.
    pub case: BlockCase,
    /// Analysis thresholds.
    pub analysis: BlockAnalysis,
    /// Impact peak of gauge 0 in the entry window (Pa).
    pub impact_peak: f32,
    /// Its time (s).
    pub impact_time: f32,
    /// When the window closed (s).
    pub window_end_time: f32,
    /// Why.
    pub window_end: WindowEnd,
    /// Still-water level (m): top fluid row + l0/2.
    pub still_water: f32,
    /// The innermost floor layer, y (m).
    pub floor: f32,
    /// Largest |angle| of the block over the run (rad) and its time (s).
    pub max_tilt: (f32, f32),
    /// Final lowest body particle, y (m).
    pub final_bottom: f32,
    /// Final highest body particle, y (m).
    pub final_top: f32,
    /// Final centre (m).
    pub final_centre: (f32, f32),
    /// Final velocity (m/s).
    pub final_velocity: (f32, f32),
    /// Lowest bottom over the run, y (m).
    pub min_bottom: f32,
    /// Final state.
    pub state: FinalState,
}

/// Case-specific results.
#[derive(Debug, Clone, PartialEq)]
pub enum Specific {
    /// Plate.
    Plate(PlateOutcome),
    /// Block.
    Block(BlockOutcome),
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Case name.
    pub name: String,
    /// Case file.
    pub source: PathBuf,
    /// Output folder (where the result is once committed).
    pub out_dir: PathBuf,
    /// The staging folder the run wrote into
    /// ([`crate::output::staging_dir`]); moved to `out_dir` by
    /// [`crate::output::commit_staging`].
    pub stage: PathBuf,
    /// Particle counts.
    pub counts: Counts,
    /// Steps taken.
    pub steps: u32,
    /// Simulated time reached (s).
    pub time: f32,
    /// Requested end time (s).
    pub end_time: f64,
    /// Wall time of the time loop (s).
    pub wall_seconds: f64,
    /// PPE solves that missed the tolerance.
    pub unconverged: u32,
    /// Most PPE iterations of one step.
    pub max_iterations: u32,
    /// Fluid particles that left the domain.
    pub out_of_domain: u32,
    /// More than [`crate::run::validation::FLUID_LOST_WARNING`] of the fluid
    /// left the domain.
    pub fluid_lost: bool,
    /// The health verdict ([`crate::run::health`]).
    pub health: crate::run::health::Verdict,
    /// Gauges.
    pub gauges: Vec<GaugeStat>,
    /// The energy budget.
    pub energy: EnergySummary,
    /// Case-specific results.
    pub specific: Specific,
    /// The time-series CSV.
    pub timeseries: PathBuf,
    /// The pressure plot.
    pub plot: PathBuf,
    /// The .pvd collection.
    pub pvd: PathBuf,
    /// Snapshots written.
    pub snapshots: usize,
    /// The snapshot figures written (`snapshots/*.svg`, `*.png`).
    pub figures: Vec<PathBuf>,
}
