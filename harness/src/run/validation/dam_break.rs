//! The dam break's run for `validate`: the front position against time.

use super::*;

/// How the surge front is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontRule {
    /// Fluid particles with `y < y_floor + band l0` count (`y_floor` = the
    /// innermost floor layer, `-l0`).
    pub band_l0: f32,
    /// `z` = their largest x plus this (in `l0`); x = 0 is the first fluid column.
    pub offset_l0: f32,
}

impl FrontRule {
    /// The rule of a dam-break file's `[analysis]`.
    pub fn of(spec: &crate::casefile::DamBreakSpec) -> FrontRule {
        FrontRule {
            band_l0: spec.file.analysis.front_band_l0,
            offset_l0: spec.file.analysis.front_offset_l0,
        }
    }
}

/// A dam-break run.
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakRun {
    /// The case.
    pub case: DamBreakCase,
    /// The front rule.
    pub rule: FrontRule,
    /// Column width `a` (m).
    pub a: f64,
    /// Gravity (m/s^2, positive).
    pub g: f64,
    /// `(t, z)` after every step, starting at t = 0 (s, m).
    pub front: Vec<(f64, f64)>,
    /// Run statistics.
    pub stats: RunStats,
    /// The frames taken for the snapshot panel.
    pub frames: FrameLog,
}

impl DamBreakRun {
    /// `(T, Z)` with `T = t sqrt(2g/a)`, `Z = z/a`.
    pub fn nondimensional(&self) -> Vec<(f64, f64)> {
        let k = (2.0 * self.g / self.a).sqrt();
        self.front
            .iter()
            .filter(|p| p.1.is_finite())
            .map(|&(t, z)| (t * k, z / self.a))
            .collect()
    }
}

pub(crate) fn front_of<const N: usize, const M: usize>(s: &Solver<N, M>, rule: FrontRule) -> f64 {
    let l0 = s.config().kernel.l0;
    let top = -l0 + rule.band_l0 * l0;
    let p = s.particles();
    let mut xmax = f32::NEG_INFINITY;
    for i in 0..s.len() {
        if p.kind[i] == Kind::Fluid && s.is_active(i) && p.y[i] < top {
            xmax = xmax.max(p.x[i]);
        }
    }
    if xmax.is_finite() {
        (xmax + rule.offset_l0 * l0) as f64
    } else {
        f64::NAN
    }
}

/// The dam break's probe: the front after every step, and the frames.
pub(crate) struct DamBreakProbe {
    case: DamBreakCase,
    rule: FrontRule,
    front: Vec<(f64, f64)>,
    frames: FrameLog,
}

impl Probe for DamBreakProbe {
    type Output = DamBreakRun;
    fn start<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>, _: &Built) {
        self.front.push((0.0, front_of(s, self.rule)));
        self.frames.record(s);
    }
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let s = step.solver;
        self.front.push((s.time() as f64, front_of(s, self.rule)));
        self.frames.record(s);
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<DamBreakRun, HarnessError> {
        let case = self.case;
        Ok(DamBreakRun {
            case,
            rule: self.rule,
            a: case.a() as f64,
            g: (-case.config.physics.gy) as f64,
            front: self.front,
            stats: end.stats,
            frames: self.frames,
        })
    }
}

/// Runs a dam break (on the current thread, which needs a large stack),
/// keeping the frames `frames` asks for.
pub fn run_dam_break(
    case: DamBreakCase,
    rule: FrontRule,
    end: f64,
    name: &str,
    slot: &Slot,
    snaps: Option<&Snapshots>,
    frames: FrameLog,
) -> Result<DamBreakRun, HarnessError> {
    let probe = DamBreakProbe {
        case,
        rule,
        front: Vec::new(),
        frames,
    };
    run_case(&case, probe, name, end, slot, snaps)
}

/// CSV of a dam-break run: `t_s,z_m,T,Z` per step.
pub fn dam_break_csv(run: &DamBreakRun) -> String {
    let k = (2.0 * run.g / run.a).sqrt();
    let mut o = crate::output::csv_run_line() + "t_s,z_m,T,Z\n";
    for &(t, z) in &run.front {
        o.push_str(&format!("{t},{z},{},{}\n", t * k, z / run.a));
    }
    o
}
