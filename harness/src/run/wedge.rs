//! Runs of the wedge benchmark: the wedge's force after every step and,
//! within a window around each analysis instant, the pressure of every
//! particle of its outer surface rows (both faces, mirror pairs), in the
//! similarity variable `x / (V t)`. What is made of them (bins, peaks,
//! coefficients) is `crate::analysis::wedge`'s.

use crate::casefile::{check_wedge_case, core_error, WedgeFile, WedgeSpec};
use crate::error::HarnessError;
use crate::output::progress::Slot;
use crate::output::snapshot::FrameLog;
use crate::run::pipeline::{run_case, End, Probe, Step};
use crate::run::time_loop::{RunStats, Snapshots};
use mps_core::cases::{Built, WedgeCase};
use mps_core::Solver;

/// One step's surface pressures inside an analysis window.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSample {
    /// Time since the keel's contact with the still surface (s).
    pub t: f64,
    /// Per outer-row particle from the keel to the chine: its horizontal
    /// distance from the keel (m; the foot of its cell on the face).
    pub x: Vec<f64>,
    /// The right face's pressure (Pa).
    pub right: Vec<f64>,
    /// The left face's (the mirror image's) pressure (Pa).
    pub left: Vec<f64>,
}

/// An analysis window: the steps within `[t (1 - a), t (1 + a)]` of an
/// instant `t` after the contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Wagner's wetted half-width at the instant, as a fraction of the
    /// wedge's half-width (the case file's value).
    pub fraction: f64,
    /// The instant, since the contact (s).
    pub t: f64,
    /// Its half-width as a fraction of `t`.
    pub a: f64,
    /// The steps in it.
    pub samples: Vec<SurfaceSample>,
}

/// One step of the history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WedgeStep {
    /// Time from the start (s).
    pub time: f64,
    /// The step (s).
    pub dt: f64,
    /// Vertical pressure force on the wedge (N/m).
    pub fy: f64,
    /// Horizontal pressure force (N/m): zero for a symmetric flow.
    pub fx: f64,
    /// Largest pressure on the outer rows (Pa), and its horizontal
    /// distance from the keel (m).
    pub p_max: f64,
    /// See `p_max`.
    pub x_max: f64,
}

/// A wedge run.
#[derive(Debug, Clone, PartialEq)]
pub struct WedgeRun {
    /// The case.
    pub case: WedgeCase,
    /// When the keel met the still surface (s from the start).
    pub contact_time: f64,
    /// Every step.
    pub history: Vec<WedgeStep>,
    /// The analysis windows.
    pub windows: Vec<Window>,
    /// Frames for the snapshot figure (at the instants, and the last step).
    pub frames: FrameLog,
    /// Run statistics.
    pub stats: RunStats,
}

struct WedgeProbe {
    case: WedgeCase,
    contact: f64,
    windows: Vec<Window>,
    history: Vec<WedgeStep>,
    frames: FrameLog,
}

impl WedgeProbe {
    /// The outer rows' positions (horizontal from the keel) and pressures.
    fn surface<const N: usize, const M: usize>(
        &self,
        s: &Solver<N, M>,
        built: &Built,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let b = s.bodies()[built.body];
        let p = s.particles();
        let (r, l) = self.case.surface_rows();
        let l0 = self.case.config.kernel.l0 as f64;
        let beta = (self.case.deadrise_deg as f64).to_radians();
        // The outer row's cell i covers s in [i, i + 1] l0 + l0 tan(b)/2
        // along the face from the apex; its foot on the face is at its
        // centre: s = (i + 1/2 + tan(b)/2) l0.
        let x = (0..r.len())
            .map(|i| (i as f64 + 0.5 + 0.5 * beta.tan()) * l0 * beta.cos())
            .collect();
        let right = r.map(|k| p.p[b.start + k] as f64).collect();
        let left = l.map(|k| p.p[b.start + k] as f64).collect();
        (x, right, left)
    }
}

impl Probe for WedgeProbe {
    type Output = WedgeRun;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, _: &Built) {
        self.frames.record(s);
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let (s, built, r) = (step.solver, step.built, step.report);
        let time = r.time as f64;
        let t = time - self.contact;
        let (x, right, left) = self.surface(s, built);
        let (mut p_max, mut x_max) = (0.0f64, 0.0f64);
        for (k, xk) in x.iter().enumerate() {
            let m = 0.5 * (right[k] + left[k]);
            if m > p_max {
                p_max = m;
                x_max = *xk;
            }
        }
        let b = s.bodies()[built.body];
        self.history.push(WedgeStep {
            time,
            dt: r.dt as f64,
            fy: b.fy as f64,
            fx: b.fx as f64,
            p_max,
            x_max,
        });
        for w in self.windows.iter_mut() {
            if t >= w.t * (1.0 - w.a) && t <= w.t * (1.0 + w.a) {
                w.samples.push(SurfaceSample {
                    t,
                    x: x.clone(),
                    right: right.clone(),
                    left: left.clone(),
                });
            }
        }
        self.frames.record(s);
    }
    fn finish<const N: usize, const M: usize>(
        mut self,
        end: End<N, M>,
    ) -> Result<WedgeRun, HarnessError> {
        let s = end.solver;
        // The last state too, unless the last instant's frame is it.
        if self
            .frames
            .frames
            .last()
            .is_none_or(|f| f.step != s.steps())
        {
            self.frames
                .frames
                .push(crate::output::snapshot::Frame::of(s));
        }
        Ok(WedgeRun {
            case: self.case,
            contact_time: self.contact,
            history: self.history,
            windows: self.windows,
            frames: self.frames,
            stats: end.stats,
        })
    }
}

/// Runs a wedge case to `end` (s) on the current thread (which needs a
/// large stack): the instants `(fraction, t since contact)` with windows of
/// half-width `a t`, frames at the instants, VTK snapshots when asked.
pub fn run_wedge(
    case: WedgeCase,
    contact: f64,
    instants: &[(f64, f64)],
    a: f64,
    end: f64,
    name: &str,
    slot: &Slot,
    snaps: Option<&Snapshots>,
) -> Result<WedgeRun, HarnessError> {
    let probe = WedgeProbe {
        case,
        contact,
        windows: instants
            .iter()
            .map(|&(fraction, t)| Window {
                fraction,
                t,
                a,
                samples: Vec::new(),
            })
            .collect(),
        history: Vec::new(),
        frames: FrameLog::new(0.0, instants.iter().map(|i| contact + i.1).collect()),
    };
    run_case(&case, probe, name, end, slot, snaps)
}

/// Builds `case` once (on a large-stack thread) to report a builder's
/// error (a wedge wider than the tank, ...) before any output is written.
pub fn build_check(
    case: WedgeCase,
    name: &str,
) -> Result<Result<(), mps_core::Error>, HarnessError> {
    crate::run::job::on_big_stack(name, move || {
        crate::run::pipeline::prepare::<WedgeProbe>(&case).map(|_| ())
    })
}

/// The case at `deadrise` (degrees) of `spec`, checked and built once (a
/// builder's error, e.g. a wedge wider than the tank, names the file's key
/// and exits 2 before anything is written).
pub fn checked_case(
    spec: &WedgeSpec,
    deadrise: f32,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    checked(spec, spec.file.case_at(deadrise), from_cli, name)
}

/// [`checked_case`] of a given case of `spec`'s file.
pub fn checked(
    spec: &WedgeSpec,
    case: WedgeCase,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    check_wedge_case(spec, &case, from_cli)?;
    build_check(case, name)?.map_err(|e| core_error(&spec.path, &spec.text, "wedge", &e, None))?;
    Ok(case)
}

/// The analysis instants `(fraction, t since contact)` of a case.
pub fn instants_of(file: &WedgeFile, case: &WedgeCase) -> Vec<(f64, f64)> {
    let t0 = WedgeFile::contact_time(case);
    file.analysis
        .instants_wetted_fraction
        .iter()
        .map(|&f| (f, WedgeFile::time_at(case, f) - t0))
        .collect()
}
