//! Still water's run for `validate`: the pressure by row against rho g h, and the quiescence.

use super::*;

/// The time-averaged pressure of one fluid row.
#[derive(Debug, Clone, PartialEq)]
pub struct RowPressure {
    /// Row index `j` (0 = bottom), by the particle's current height `round(y / l0)`.
    pub row: u32,
    /// Height of the row, `j l0` (m).
    pub y: f64,
    /// Pressure head, `HydrostaticCase::head(j)` (m).
    pub head: f64,
    /// Mean pressure over the particles and steps of the window (Pa).
    pub mean: f64,
    /// `rho g head` (Pa).
    pub reference: f64,
    /// Particle samples averaged.
    pub samples: u64,
}

/// A still-water run.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticRun {
    /// The case.
    pub case: HydrostaticCase,
    /// Start of the averaging window (s); it ends at the end time.
    pub average_from: f64,
    /// Rows, bottom first.
    pub rows: Vec<RowPressure>,
    /// Largest fluid speed in the window (m/s).
    pub speed_max: f64,
    /// Run statistics.
    pub stats: RunStats,
}

impl HydrostaticRun {
    /// Relative error of the bottom row, `(P - rho g h) / rho g h`.
    pub fn bottom_error(&self) -> Option<f64> {
        self.rows
            .first()
            .filter(|r| r.samples > 0 && r.reference > 0.0)
            .map(|r| (r.mean - r.reference) / r.reference)
    }
}

/// Still water's probe: the mean pressure per row from `average_from` on.
pub(crate) struct HydrostaticProbe {
    case: HydrostaticCase,
    average_from: f64,
    sum: Vec<f64>,
    cnt: Vec<u64>,
    speed: f64,
}

impl Probe for HydrostaticProbe {
    type Output = HydrostaticRun;
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let s = step.solver;
        if (s.time() as f64) < self.average_from {
            return;
        }
        let (depth, l0) = (self.case.depth as usize, self.case.config.kernel.l0);
        let p = s.particles();
        for i in 0..s.len() {
            if p.kind[i] != Kind::Fluid || !s.is_active(i) {
                continue;
            }
            let j = (p.y[i] / l0 + 0.5).floor();
            if j >= 0.0 && (j as usize) < depth {
                self.sum[j as usize] += p.p[i] as f64;
                self.cnt[j as usize] += 1;
            }
            self.speed = self
                .speed
                .max(((p.u[i] * p.u[i] + p.v[i] * p.v[i]) as f64).sqrt());
        }
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<HydrostaticRun, HarnessError> {
        let case = self.case;
        let l0 = case.config.kernel.l0;
        let rho_g = case.config.physics.rho as f64 * (-case.config.physics.gy) as f64;
        let (sum, cnt) = (&self.sum, &self.cnt);
        let rows = (0..case.depth as usize)
            .map(|j| {
                let head = case.head(j as u32) as f64;
                RowPressure {
                    row: j as u32,
                    y: j as f64 * l0 as f64,
                    head,
                    mean: if cnt[j] > 0 {
                        sum[j] / cnt[j] as f64
                    } else {
                        f64::NAN
                    },
                    reference: rho_g * head,
                    samples: cnt[j],
                }
            })
            .collect();
        Ok(HydrostaticRun {
            case,
            average_from: self.average_from,
            rows,
            speed_max: self.speed,
            stats: end.stats,
        })
    }
}

/// Runs the still-water case (on a large-stack thread).
pub fn run_hydrostatic(
    case: HydrostaticCase,
    average_from: f64,
    end: f64,
    name: &str,
    slot: &Slot,
    snaps: Option<&Snapshots>,
) -> Result<HydrostaticRun, HarnessError> {
    let depth = case.depth as usize;
    let probe = HydrostaticProbe {
        case,
        average_from,
        sum: vec![0.0; depth],
        cnt: vec![0; depth],
        speed: 0.0,
    };
    run_case(&case, probe, name, end, slot, snaps)
}

/// CSV of the pressure profile.
pub fn hydrostatic_csv(run: &HydrostaticRun) -> String {
    let mut o = crate::output::csv_run_line()
        + "row,y_m,head_m,p_mean_pa,rho_g_head_pa,error_percent,samples\n";
    for r in &run.rows {
        let e = if r.reference > 0.0 {
            format!("{}", 100.0 * (r.mean - r.reference) / r.reference)
        } else {
            String::new()
        };
        o.push_str(&format!(
            "{},{},{},{},{},{e},{}\n",
            r.row, r.y, r.head, r.mean, r.reference, r.samples
        ));
    }
    o
}
