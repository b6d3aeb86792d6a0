//! Building and running cases: the solvers live in `Box`es made on threads
//! with a large stack; each case runs single-threaded (so deterministically)
//! and several cases run at once on a small pool of such threads.

use crate::casefile::{core_error, BlockAnalysis, RunSettings};
use crate::error::HarnessError;
use crate::output::plot;
use crate::output::progress::{self, Slot};
use crate::output::snapshot::{self, Frame, FrameLog, Shown};
use crate::output::{self, write_file};
use crate::run::pipeline::{prepare, Probe, Ready};
pub use crate::run::pool::SOLVER_STACK;
use crate::run::pool::{self, Task};
use crate::run::time_loop::{RunStats, Snapshots};
pub use crate::run::tracker::WindowEnd;
use crate::run::tracker::{body_extent, BlockTracker};
use mps_core::cases::{BlockCase, Built, Counts, PlateCase};
use mps_core::{Kind, Solver, StepReport};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The case of a job.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JobCase {
    /// The plate entry.
    Plate(PlateCase),
    /// The block drop, with its analysis thresholds.
    Block(BlockCase, BlockAnalysis),
}

/// One case to run.
pub struct Job {
    /// Name (`plate_2deg`, `block_500`), also the default output folder.
    pub name: String,
    /// The case file.
    pub source: PathBuf,
    /// End time and snapshot interval.
    pub settings: RunSettings,
    /// Output folder.
    pub out_dir: PathBuf,
    /// The builder's result.
    pub built: Built,
    /// The case.
    pub case: JobCase,
    /// The built solver ([`crate::run::pipeline`]).
    pub ready: Box<dyn Ready<JobProbe>>,
}

/// Runs `f` on a thread with [`SOLVER_STACK`] and returns its result.
pub fn on_big_stack<T: Send + 'static>(
    name: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, HarnessError> {
    std::thread::Builder::new()
        .name(name.to_string())
        .stack_size(SOLVER_STACK)
        .spawn(f)
        .map_err(|e| HarnessError::runtime(format!("cannot start a solver thread: {e}")))?
        .join()
        .map_err(|_| HarnessError::runtime(format!("{name}: the solver thread panicked")))
}

/// Builds a job's case (on a large-stack thread). Errors name the file's keys.
fn prepare_job(
    name: String,
    source: &Path,
    text: &str,
    case: JobCase,
    settings: RunSettings,
    out_dir: PathBuf,
) -> Result<Job, HarnessError> {
    let (res, table) = match case {
        JobCase::Plate(c) => (
            on_big_stack(&name, move || prepare::<JobProbe>(&c))?,
            "plate",
        ),
        JobCase::Block(c, _) => (
            on_big_stack(&name, move || prepare::<JobProbe>(&c))?,
            "block",
        ),
    };
    let ready = res.map_err(|e| core_error(source, text, table, &e, None))?;
    Ok(Job {
        name,
        source: source.to_path_buf(),
        settings,
        out_dir,
        built: *ready.built(),
        case,
        ready,
    })
}

/// Builds a plate case (on a large-stack thread). Errors name the file's keys.
pub fn prepare_plate(
    name: String,
    source: &Path,
    text: &str,
    case: PlateCase,
    settings: RunSettings,
    out_dir: PathBuf,
) -> Result<Job, HarnessError> {
    prepare_job(name, source, text, JobCase::Plate(case), settings, out_dir)
}

/// Builds a block case (on a large-stack thread).
pub fn prepare_block(
    name: String,
    source: &Path,
    text: &str,
    case: BlockCase,
    analysis: BlockAnalysis,
    settings: RunSettings,
    out_dir: PathBuf,
) -> Result<Job, HarnessError> {
    prepare_job(
        name,
        source,
        text,
        JobCase::Block(case, analysis),
        settings,
        out_dir,
    )
}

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
    /// The case run.
    pub case: PlateCase,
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

/// Frames of the plate's impact panel: one per millisecond (s).
pub const IMPACT_FRAME_INTERVAL: f64 = 1.0e-3;
/// Instants of the plate's impact panel, relative to the peak (s).
pub const IMPACT_PANEL: [f64; 4] = [-2.0e-3, 0.0, 2.0e-3, 5.0e-3];
/// Instants of the block's panel, from release to the end.
pub const BLOCK_PANEL: usize = 6;

/// One row of the time series.
struct Row {
    r: StepReport,
    gauges: Vec<f32>,
    readings: Vec<f32>,
    body: [f32; 6],
    energy: mps_core::Energy,
}

fn row_of<const N: usize, const M: usize>(s: &Solver<N, M>, r: StepReport, body: usize) -> Row {
    let b = s.bodies()[body];
    Row {
        r,
        gauges: s.gauges().iter().map(|g| g.value).collect(),
        readings: s.gauges().iter().map(|g| g.reading).collect(),
        body: [b.cx, b.cy, b.angle, b.vx, b.vy, b.omega],
        energy: s.energy(),
    }
}

/// Columns of the energy budget in the CSV (J/m), in the order written.
pub const ENERGY_COLUMNS: [&str; 10] = [
    "fluid_kinetic_j_m",
    "fluid_potential_j_m",
    "bodies_kinetic_j_m",
    "bodies_potential_j_m",
    "work_forced_j_m",
    "work_gravity_j_m",
    "work_pressure_j_m",
    "work_collision_j_m",
    "work_shifting_j_m",
    "energy_excess_j_m",
];

fn energy_summary(rows: &[Row]) -> EnergySummary {
    let initial = rows[0].energy;
    let (mut excess_max, mut excess_t) = (f64::NEG_INFINITY, 0.0f32);
    for row in rows {
        let e = row.energy.excess_over(&initial);
        if e > excess_max {
            excess_max = e;
            excess_t = row.r.time;
        }
    }
    EnergySummary {
        initial,
        last: rows[rows.len() - 1].energy,
        excess_max,
        excess_t,
    }
}

fn csv(rows: &[Row], ngauges: usize) -> String {
    let mut o = String::with_capacity(rows.len() * 160);
    o.push_str(&crate::output::csv_run_line());
    o.push_str("time_s,dt_s,ppe_iterations,ppe_residual,ppe_converged,u_max_m_s,surface_particles,surface_enclosed,pressures_clamped,out_of_domain");
    for g in 0..ngauges {
        let _ = write!(o, ",gauge{g}_pa");
    }
    for g in 0..ngauges {
        let _ = write!(o, ",gauge{g}_sensor_pa");
    }
    o.push_str(",body_x_m,body_y_m,body_angle_rad,body_vx_m_s,body_vy_m_s,body_omega_rad_s");
    for c in ENERGY_COLUMNS {
        let _ = write!(o, ",{c}");
    }
    o.push('\n');
    let e0 = rows.first().map(|r| r.energy).unwrap_or_default();
    for row in rows {
        let r = &row.r;
        let _ = write!(
            o,
            "{},{},{},{},{},{},{},{},{},{}",
            r.time,
            r.dt,
            r.iterations,
            r.residual,
            r.converged as u8,
            r.u_max,
            r.surface,
            r.surface_enclosed,
            r.clamped,
            r.out_of_domain
        );
        for g in row.gauges.iter().chain(row.readings.iter()) {
            let _ = write!(o, ",{g}");
        }
        for b in &row.body {
            let _ = write!(o, ",{b}");
        }
        let e = &row.energy;
        let w = &e.work;
        for v in [
            e.fluid_kinetic,
            e.fluid_potential,
            e.bodies_kinetic,
            e.bodies_potential,
            w.forced,
            w.gravity,
            w.pressure,
            w.collision,
            w.shifting,
            e.excess_over(&e0),
        ] {
            let _ = write!(o, ",{v}");
        }
        o.push('\n');
    }
    o
}

/// Plate: records the fluid particle nearest the bottom centre whenever the
/// overall raw gauge maximum rises. Table 2 gives the particle "when Cp
/// indicates the maximum peak", the paper's Cp being a particle's pressure
/// peak, so the raw peak (not the transducer's) sets the time: at contact a
/// particle's velocity changes from step to step (0 deg: v = -0.75 m/s at
/// the raw peak, +0.19 m/s one step later at the transducer peak).
struct PlateTracker {
    best: f32,
    peak: Option<PeakCapture>,
}

impl PlateTracker {
    fn after_step<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
        plate_ny: u16,
    ) {
        let (mut best, mut which) = (self.best, usize::MAX);
        for (k, g) in s.gauges().iter().enumerate() {
            if g.max > best {
                best = g.max;
                which = k;
            }
        }
        if which == usize::MAX {
            return;
        }
        self.best = best;
        let b = s.bodies()[built.body];
        let l0 = s.config().l0;
        let hy = (plate_ny as f32 - 1.0) * 0.5 * l0;
        // Body-frame (0, -hy) in the global frame.
        let (sa, ca) = (b.angle.sin(), b.angle.cos());
        let centre = (b.cx + sa * hy, b.cy - ca * hy);
        let p = s.particles();
        let mut near: Option<(usize, f32)> = None;
        for i in 0..s.len() {
            if p.kind[i] != Kind::Fluid || !s.is_active(i) {
                continue;
            }
            let d2 = (p.x[i] - centre.0).powi(2) + (p.y[i] - centre.1).powi(2);
            if near.map(|(_, b)| d2 < b).unwrap_or(true) {
                near = Some((i, d2));
            }
        }
        if let Some((i, d2)) = near {
            self.peak = Some(PeakCapture {
                time: s.time(),
                step: s.steps(),
                gauge: which,
                pressure: best,
                particle: i,
                x: p.x[i],
                y: p.y[i],
                u: p.u[i],
                v: p.v[i],
                distance: d2.sqrt(),
                centre,
            });
        }
    }
}

enum Tracker {
    Plate(PlateTracker, PlateCase),
    Block(BlockTracker, BlockCase),
}

impl Tracker {
    fn after_step<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        match self {
            Tracker::Plate(t, c) => t.after_step(s, built, c.plate_ny),
            Tracker::Block(t, _) => t.after_step(s, built),
        }
    }
}

/// The probe of `harness plate/block/run/sweep`: the time series (one row
/// per step, written to `gauges.csv`), the case's tracker, and at the end
/// the CSV, the pressure plot and the [`Outcome`].
pub struct JobProbe {
    name: String,
    source: PathBuf,
    settings: RunSettings,
    /// The staging folder the run writes into.
    out: PathBuf,
    /// Where the result goes once complete.
    final_dir: PathBuf,
    tracker: Tracker,
    rows: Vec<Row>,
    /// Frames for the snapshot figures.
    frames: FrameLog,
    /// The frame at the largest transducer reading so far (plate), with it.
    peak: Option<(f32, Frame)>,
}

impl JobProbe {
    /// Keeps a frame whenever the largest transducer reading of any gauge
    /// rises: the instant of the overall peak Cp.
    fn watch_peak<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>) {
        let top = s
            .gauges()
            .iter()
            .map(|g| g.reading_max)
            .fold(0.0f32, f32::max);
        if top > 0.0 && self.peak.as_ref().is_none_or(|(p, _)| top > *p) {
            self.peak = Some((top, Frame::of(s)));
        }
    }
}

/// Writes the run's snapshot figures into `out/snapshots/`; returns their
/// final paths (under `final_dir`).
fn write_figures(
    job: &str,
    tracker: &Tracker,
    frames: &FrameLog,
    peak: Option<&(f32, Frame)>,
    rho: f32,
    out: &Path,
    final_dir: &Path,
) -> Result<Vec<PathBuf>, HarnessError> {
    let dir = out.join("snapshots");
    std::fs::create_dir_all(&dir)
        .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
    let top = |fs: &[&Frame]| fs.iter().map(|f| f.p_max()).fold(0.0f32, f32::max);
    let mut files: Vec<(&str, Vec<u8>)> = Vec::new();
    match tracker {
        Tracker::Plate(_, c) => {
            let q = 0.5 * rho * c.velocity * c.velocity;
            let (caption, peak_frame) = match peak {
                Some((p, f)) => (
                    format!(
                        "overall peak transducer reading {:.1} kPa, Cp = {:.2}",
                        p / 1000.0,
                        p / q
                    ),
                    Some(f),
                ),
                None => (
                    "no pressure on the gauges yet: the last instant".to_string(),
                    None,
                ),
            };
            let Some(pf) = peak_frame.or(frames.frames.last()) else {
                return Ok(Vec::new());
            };
            // The scale's top: the peak transducer reading (what Cp is
            // made of); the one-particle spikes above it take the top colour.
            let p_top = match peak {
                Some((p, _)) => *p,
                None => top(&[pf]),
            };
            let title = format!(
                "{job}: the plate at {} deg entering at {} m/s, fluid pressure at the peak",
                c.angle_deg, c.velocity
            );
            let one = [Shown {
                frame: pf,
                caption: caption.clone(),
            }];
            files.push((
                "peak.svg",
                snapshot::panel_svg(&title, &one, p_top).into_bytes(),
            ));
            files.push((
                "peak.png",
                snapshot::frame_png(pf, p_top, 800).map_err(|e| {
                    HarnessError::runtime(format!("{job}: cannot encode peak.png: {e}"))
                })?,
            ));
            // The impact panel: instants around the peak (the peak frame
            // itself at 0), or spread over the run without one.
            let picked: Vec<(&Frame, String)> = match peak {
                Some((_, f)) => IMPACT_PANEL
                    .iter()
                    .filter_map(|&d| {
                        let fr = if d == 0.0 {
                            Some(f)
                        } else {
                            frames.nearest(f.time as f64 + d)
                        }?;
                        Some((fr, format!("peak {:+.0} ms", d * 1000.0)))
                    })
                    .collect(),
                None => frames
                    .spread(IMPACT_PANEL.len())
                    .into_iter()
                    .map(|f| (f, "no peak yet".to_string()))
                    .collect(),
            };
            let shown: Vec<Shown> = picked
                .iter()
                .map(|(f, c)| Shown {
                    frame: f,
                    caption: c.clone(),
                })
                .collect();
            let fs: Vec<&Frame> = picked.iter().map(|(f, _)| *f).collect();
            let title = format!("{job}: around the impact, fluid pressure on one scale");
            let scale = peak.map(|(p, _)| *p).unwrap_or_else(|| top(&fs));
            files.push((
                "impact.svg",
                snapshot::panel_svg(&title, &shown, scale).into_bytes(),
            ));
        }
        Tracker::Block(_, c) => {
            let fs = frames.spread(BLOCK_PANEL);
            let shown: Vec<Shown> = fs
                .iter()
                .enumerate()
                .map(|(k, f)| Shown {
                    frame: f,
                    caption: if k == 0 {
                        "release".into()
                    } else {
                        format!("instant {k}")
                    },
                })
                .collect();
            let title = format!(
                "{job}: the {} kg/m^3 block from release to the end of the run",
                c.density
            );
            files.push((
                "drop.svg",
                snapshot::panel_svg(&title, &shown, top(&fs)).into_bytes(),
            ));
        }
    }
    let mut paths = Vec::new();
    for (name, bytes) in files {
        write_file(&dir.join(name), &bytes)?;
        paths.push(final_dir.join("snapshots").join(name));
    }
    Ok(paths)
}

impl Probe for JobProbe {
    type Output = Outcome;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        let r = StepReport {
            converged: true,
            ..StepReport::default()
        };
        self.rows.push(row_of(s, r, built.body));
        self.frames.record(s);
    }
    fn after_step<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
        r: StepReport,
    ) {
        self.tracker.after_step(s, built);
        self.rows.push(row_of(s, r, built.body));
        self.frames.record(s);
        if matches!(self.tracker, Tracker::Plate(..)) {
            self.watch_peak(s);
        }
    }
    fn finish<const N: usize, const M: usize>(
        self,
        s: &Solver<N, M>,
        built: &Built,
        stats: RunStats,
    ) -> Result<Outcome, HarnessError> {
        let JobProbe {
            name,
            source,
            settings,
            out,
            final_dir,
            tracker,
            rows,
            frames,
            peak,
        } = self;
        let (job_name, out, final_dir, built) =
            (name.as_str(), out.as_path(), final_dir.as_path(), *built);
        let ngauges = s.gauges().len();
        let (wall, unconverged, max_it) =
            (stats.wall_seconds, stats.unconverged, stats.max_iterations);

        let timeseries = out.join("gauges.csv");
        write_file(&timeseries, csv(&rows, ngauges).as_bytes())?;
        let times: Vec<f64> = rows.iter().map(|r| r.r.time as f64).collect();
        let gauges: Vec<GaugeStat> = s
            .gauges()
            .iter()
            .map(|g| GaugeStat {
                local_x: g.local_x,
                local_y: g.local_y,
                max: g.max,
                t_max: g.t_max,
                step_max: g.step_max,
                face: g.face,
                tau: g.tau,
                reading_max: g.reading_max,
                reading_t_max: g.reading_t_max,
            })
            .collect();
        let energy = energy_summary(&rows);
        let series: Vec<(String, Vec<f64>)> = (0..ngauges)
            .map(|k| {
                let label = match &tracker {
                    Tracker::Plate(..) => format!("gauge {k} (x = {:+.3} m)", gauges[k].local_x),
                    Tracker::Block(..) => format!("gauge {k} (bottom centre)"),
                };
                (label, rows.iter().map(|r| r.gauges[k] as f64).collect())
            })
            .collect();
        let title = match &tracker {
            Tracker::Plate(_, c) => format!(
                "{job_name}: plate bottom pressure, alpha = {} deg, U = {} m/s",
                c.angle_deg, c.velocity
            ),
            Tracker::Block(_, c) => format!(
                "{job_name}: block bottom-centre pressure, {} kg/m^3",
                c.density
            ),
        };
        let plot_path = out.join("pressure.svg");
        write_file(
            &plot_path,
            plot::pressure_history(&title, &times, &series)?.as_bytes(),
        )?;

        let figures = write_figures(
            job_name,
            &tracker,
            &frames,
            peak.as_ref(),
            s.config().rho,
            out,
            final_dir,
        )?;

        let last = s.last_report();
        let specific = match tracker {
            Tracker::Plate(t, case) => {
                let (lo, _) = body_extent(s, built.body);
                Specific::Plate(PlateOutcome {
                    case,
                    peak: t.peak,
                    final_low_y: lo,
                })
            }
            Tracker::Block(t, case) => {
                let l0 = case.config.l0;
                let still = case.still_water();
                let (lo, hi) = body_extent(s, built.body);
                let b = s.bodies()[built.body];
                let state = if lo - t.floor <= t.analysis.bottom_contact_l0 * l0 {
                    FinalState::HitsBottom
                } else if hi > still {
                    FinalState::Floats
                } else {
                    FinalState::Hangs
                };
                let (end_time, end) = if t.open {
                    (s.time(), WindowEnd::EndOfRun)
                } else {
                    (t.end_time, t.end)
                };
                Specific::Block(BlockOutcome {
                    case,
                    analysis: t.analysis,
                    impact_peak: t.peak,
                    impact_time: t.peak_time,
                    window_end_time: end_time,
                    window_end: end,
                    still_water: still,
                    floor: t.floor,
                    final_bottom: lo,
                    final_top: hi,
                    final_centre: (b.cx, b.cy),
                    final_velocity: (b.vx, b.vy),
                    min_bottom: t.min_bottom,
                    max_tilt: t.max_tilt,
                    state,
                })
            }
        };
        Ok(Outcome {
            name: job_name.to_string(),
            source: source.to_path_buf(),
            out_dir: final_dir.to_path_buf(),
            stage: out.to_path_buf(),
            counts: built.counts,
            steps: s.steps(),
            time: s.time(),
            end_time: settings.end_time,
            wall_seconds: wall,
            unconverged,
            max_iterations: max_it,
            out_of_domain: last.out_of_domain,
            fluid_lost: stats.fluid_lost,
            health: stats.health.clone(),
            gauges,
            energy,
            specific,
            timeseries: final_dir.join("gauges.csv"),
            plot: final_dir.join("pressure.svg"),
            pvd: final_dir.join("particles.pvd"),
            snapshots: stats.snapshots,
            figures,
        })
    }
}

/// Runs one job on the current thread (which must have a large stack).
pub fn run_job(job: Job, slot: &Slot) -> Result<Outcome, HarnessError> {
    let Job {
        name,
        source,
        settings,
        out_dir,
        case,
        ready,
        ..
    } = job;
    let stage = crate::output::begin_staging(&out_dir, crate::output::claim::Purpose::Case)?;
    let tracker = match case {
        JobCase::Plate(c) => Tracker::Plate(
            PlateTracker {
                best: 0.0,
                peak: None,
            },
            c,
        ),
        JobCase::Block(c, analysis) => Tracker::Block(BlockTracker::new(analysis, c.floor()), c),
    };
    let snaps = Snapshots {
        dir: stage.clone(),
        interval: settings.output_interval,
    };
    let frames = match case {
        JobCase::Plate(_) => FrameLog::new(IMPACT_FRAME_INTERVAL, Vec::new()),
        JobCase::Block(..) => FrameLog::new(settings.output_interval, Vec::new()),
    };
    let probe = JobProbe {
        frames,
        peak: None,
        name: name.clone(),
        source,
        settings,
        out: stage.clone(),
        final_dir: out_dir,
        tracker,
        rows: Vec::new(),
    };
    let r = ready.run(
        probe,
        &name,
        settings.end_time,
        slot,
        Some(&snaps),
        settings.allow_unhealthy,
    );
    if r.is_err() {
        crate::output::abandon_staging(&stage);
    }
    r
}

/// Runs `jobs` on up to `threads` large-stack worker threads, showing
/// progress in `mode`. Jobs start in the given order; results come back in it.
pub fn execute(
    jobs: Vec<Job>,
    threads: usize,
    mode: progress::Mode,
) -> Vec<Result<Outcome, HarnessError>> {
    let tasks = jobs
        .into_iter()
        .map(|job| Task {
            name: job.name.clone(),
            end_time: job.settings.end_time,
            // Equal costs: the pool keeps the given order.
            cost: 0.0,
            run: Box::new(move |slot: &Slot| run_job(job, slot)),
        })
        .collect();
    pool::run_tasks(tasks, threads, mode)
}

/// A one-line description of the particle counts.
pub fn counts_line(c: &Counts, body: &str) -> String {
    format!(
        "{} particles = {} fluid + {} {body} + {} wall/dummy ({} wall + {} dummy)",
        c.total(),
        c.fluid,
        c.rigid,
        c.wall + c.dummy,
        c.wall,
        c.dummy
    )
}

/// `path` for reports.
pub fn shown(p: &Path) -> String {
    output::display_path(p)
}
