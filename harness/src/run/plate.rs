//! The plate's record, one for every command that runs the plate (`plate`,
//! `sweep`, `validate`, `converge`): after every step the gauges' point and
//! face readings, the plate's force and the energy; when the overall gauge
//! maximum rises, the plate's pressures. The analyses (Cp, impulse,
//! symmetry) read its [`PlateRun`]; `harness plate` adds its outputs around
//! it ([`crate::run::job`]).

use crate::run::time_loop::RunStats;
use mps_core::cases::{Built, PlateCase};
use mps_core::{Energy, Solver, StepReport};

/// `0.5 rho U^2` of a plate case (Pa): the reference pressure of its Cp.
pub fn dynamic_pressure(case: &PlateCase) -> f64 {
    0.5 * case.config.physics.rho as f64 * (case.velocity as f64).powi(2)
}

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
    /// Each gauge's transducer input, before its low-pass (Pa): the face
    /// traction or the face's particle pressures (the case's `sensor`).
    pub faces: Vec<f64>,
    /// Vertical pressure force of the water on the plate (N/m).
    pub force: f64,
    /// Energy state and work so far (J/m).
    pub energy: mps_core::Energy,
}

/// A plate run: what its probe recorded. Its analyses (Cp, the contact,
/// the impulses, the energy created) are in [`crate::analysis::plate_run`].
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
    /// Per gauge: the largest load on the point's particle columns (Pa,
    /// `Gauge::point_traction_max`): the raw one-particle load.
    pub point_loads: Vec<f32>,
    /// State at the overall peak.
    pub peak: Option<PlatePeak>,
    /// Every step (the initial state first).
    pub history: Vec<PlateSample>,
    /// Run statistics.
    pub stats: RunStats,
}

/// Records a plate run step by step into a [`PlateRun`].
pub(crate) struct PlateRecord {
    case: PlateCase,
    /// The overall gauge maximum so far (Pa).
    best: f32,
    peak: Option<PlatePeak>,
    history: Vec<PlateSample>,
}

impl PlateRecord {
    /// Nothing recorded yet.
    pub(crate) fn new(case: PlateCase) -> Self {
        PlateRecord {
            case,
            best: 0.0,
            peak: None,
            history: Vec::new(),
        }
    }

    /// The case recorded.
    pub(crate) fn case(&self) -> &PlateCase {
        &self.case
    }

    /// The state of `s` at `time`, after a step `dt` (s), with its energy
    /// `energy` (`s.energy()`, which a caller that also writes it computes
    /// once per step).
    fn sample<const N: usize, const M: usize>(
        s: &Solver<N, M>,
        built: &Built,
        (time, dt): (f64, f64),
        energy: Energy,
    ) -> PlateSample {
        PlateSample {
            time,
            dt,
            gauges: s.gauges().iter().map(|g| g.value as f64).collect(),
            faces: s.gauges().iter().map(|g| g.face_value as f64).collect(),
            force: s.bodies()[built.body].fy as f64,
            energy,
        }
    }

    /// The initial state, whose energy is `energy`.
    pub(crate) fn start<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
        energy: Energy,
    ) {
        self.history
            .push(Self::sample(s, built, (0.0, 0.0), energy));
    }

    /// Records the step `r` that left `s` (its energy `energy`); when a
    /// gauge's running maximum raised the overall one, keeps the plate's
    /// state and returns that gauge and the new maximum (Pa).
    pub(crate) fn after_step<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
        r: &StepReport,
        energy: Energy,
    ) -> Option<(usize, f32)> {
        let at = (r.time as f64, r.dt as f64);
        self.history.push(Self::sample(s, built, at, energy));
        let mut which = None;
        for (k, g) in s.gauges().iter().enumerate() {
            if g.max > self.best {
                self.best = g.max;
                which = Some(k);
            }
        }
        let which = which?;
        let b = s.bodies()[built.body];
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
        Some((which, self.best))
    }

    /// The run, from the record and the solver at the end.
    pub(crate) fn finish<const N: usize, const M: usize>(
        self,
        s: &Solver<N, M>,
        stats: RunStats,
    ) -> PlateRun {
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
        let point_loads = s.gauges().iter().map(|g| g.point_traction_max).collect();
        PlateRun {
            case: self.case,
            q: dynamic_pressure(&self.case),
            gauges,
            readings,
            point_loads,
            peak: self.peak,
            history: self.history,
            stats,
        }
    }
}
