//! Building and running cases: the solvers live in `Box`es made on threads
//! with a large stack; each case runs single-threaded (so deterministically)
//! and several cases run at once on a small pool of such threads.

use crate::casefile::{core_error, BlockAnalysis, RunSettings};
use crate::error::HarnessError;
use crate::output::plot;
use crate::output::progress::{self, Slot};
use crate::output::snapshot::{self, Frame, FrameLog, Shown};
use crate::output::{self, write_file};
use crate::run::pipeline::{prepare, End, Probe, Ready, Step};
use crate::run::plate::PlateRecord;
pub use crate::run::pool::SOLVER_STACK;
use crate::run::pool::{self, Task};
use crate::run::time_loop::Snapshots;
pub use crate::run::tracker::WindowEnd;
use crate::run::tracker::{body_extent, BlockTracker};
use mps_core::cases::{BlockCase, Built, Counts, PlateCase};
use mps_core::{Energy, Solver, StepReport};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

mod figures;
mod outcome;
mod rows;

use figures::*;
pub use outcome::*;
use rows::*;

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

/// Frames of the plate's impact panel: one per millisecond (s).
pub const IMPACT_FRAME_INTERVAL: f64 = 1.0e-3;
/// Instants of the plate's impact panel, relative to the peak (s).
pub const IMPACT_PANEL: [f64; 4] = [-2.0e-3, 0.0, 2.0e-3, 5.0e-3];
/// Instants of the block's panel, from release to the end.
pub const BLOCK_PANEL: usize = 6;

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

/// Plate: records the fluid particle nearest the bottom centre whenever the
/// overall raw gauge maximum rises. Table 2 gives the particle "when Cp
/// indicates the maximum peak", the paper's Cp being a particle's pressure
/// peak, so the raw peak (not the transducer's) sets the time: at contact a
/// particle's velocity changes from step to step (0 deg: v = -0.75 m/s at
/// the raw peak, +0.19 m/s one step later at the transducer peak).
struct PlateTracker {
    record: PlateRecord,
    peak: Option<PeakCapture>,
}

impl PlateTracker {
    fn after_step<const N: usize, const M: usize>(&mut self, step: &Step<N, M>, energy: Energy) {
        let (s, built) = (step.solver, step.built);
        let Some((which, best)) = self.record.after_step(s, built, &step.report, energy) else {
            return;
        };
        let b = s.bodies()[built.body];
        let hy = self.record.case().half_size().1;
        // Body-frame (0, -hy) in the global frame.
        let (sa, ca) = (b.angle.sin(), b.angle.cos());
        let centre = (b.cx + sa * hy, b.cy - ca * hy);
        let p = s.particles();
        if let Some((i, distance)) = s.nearest_fluid(centre.0, centre.1) {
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
                distance,
                centre,
            });
        }
    }
}

/// The case's tracker (the plate's holds its case in its record).
enum Tracker {
    Plate(PlateTracker),
    Block(BlockTracker, BlockCase),
}

impl Tracker {
    /// The initial state, whose energy is `energy` (its CSV row's).
    fn start<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
        energy: Energy,
    ) {
        if let Tracker::Plate(t) = self {
            t.record.start(s, built, energy);
        }
    }
    /// After a step whose energy is `energy` (its CSV row's).
    fn after_step<const N: usize, const M: usize>(&mut self, step: &Step<N, M>, energy: Energy) {
        match self {
            Tracker::Plate(t) => t.after_step(step, energy),
            Tracker::Block(t, _) => t.after_step(step.solver, step.built),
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

impl Probe for JobProbe {
    type Output = Outcome;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, built: &Built) {
        let r = StepReport {
            converged: true,
            ..StepReport::default()
        };
        let row = row_of(s, r, built.body);
        self.tracker.start(s, built, row.energy);
        self.rows.push(row);
        self.frames.record(s);
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let s = step.solver;
        let row = row_of(s, step.report, step.built.body);
        self.tracker.after_step(&step, row.energy);
        self.rows.push(row);
        self.frames.record(s);
        if matches!(self.tracker, Tracker::Plate(..)) {
            self.watch_peak(s);
        }
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<Outcome, HarnessError> {
        let End {
            solver: s,
            built,
            stats,
        } = end;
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
            Tracker::Plate(t) => {
                let c = t.record.case();
                format!(
                    "{job_name}: plate bottom pressure, alpha = {} deg, U = {} m/s",
                    c.angle_deg, c.velocity
                )
            }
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

        let figures = write_figures(job_name, &tracker, &frames, peak.as_ref(), out, final_dir)?;

        let last = s.last_report();
        let specific = match tracker {
            Tracker::Plate(t) => {
                let (lo, _) = body_extent(s, built.body);
                Specific::Plate(PlateOutcome {
                    run: Box::new(t.record.finish(s, stats.clone())),
                    peak: t.peak,
                    final_low_y: lo,
                })
            }
            Tracker::Block(t, case) => {
                let l0 = case.config.kernel.l0;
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
        JobCase::Plate(c) => Tracker::Plate(PlateTracker {
            record: PlateRecord::new(c),
            peak: None,
        }),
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
    let opts = crate::run::pipeline::RunOptions {
        snaps: Some(&snaps),
        allow_unhealthy: settings.allow_unhealthy,
        mark: &mut |_| {},
    };
    let r = ready.run(probe, &name, settings.end_time, slot, opts);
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
