//! The health verdict of a run: a run that creates energy out of nothing,
//! whose particles outrun the case's own speed scale by far, or whose step
//! collapses has blown up, whatever else it prints. The time loop checks
//! every step ([`Monitor::check`]) and ends such a run with an error (exit
//! 1, one line) unless the case file opts in to keep going (`[output]
//! allow_unhealthy = true`); the verdict and its figures go into the run's
//! summary. Fluid leaving the domain is not a verdict (the paper's plate
//! spills over the brim, as it should in that tank): it stays a warning.

use mps_core::{Energy, Solver, StepReport};

/// Created energy (`E - E0 - W`, [`Energy::excess_over`]) above this
/// multiple of the case's energy scale is a blow-up: the scheme made more
/// energy than the whole problem holds. The scale is `|E0| + |W_forced| +
/// K`: the energy at the start, the work the forced bodies have done, and
/// `K = rho u^2 A / 2`, the kinetic energy of the water moving at the case's
/// speed scale `u` (below; `A` the water's area), which keeps the limit
/// meaningful when the start holds no energy (the wedge, without gravity).
pub const ENERGY_FACTOR: f64 = 1.0;
/// A particle faster than this multiple of the case's speed scale,
/// `sqrt(2 |g| H)` (`H` the grid domain's height) plus the fastest forced
/// body's speed, plus 0.1 m/s, is a blow-up (the plate's and the wedge's
/// jets stay below 10 times).
pub const SPEED_FACTOR: f64 = 100.0;
/// A step below this fraction of the case's own Courant step `C l0 / u`,
/// `u` the speed scale above, is a collapse.
pub const STEP_FLOOR: f64 = 1.0e-4;

/// The limits of a case and what the run has reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether the run stayed within every limit.
    pub healthy: bool,
    /// The first limit crossed, in words.
    pub reason: Option<String>,
    /// The case's speed scale (m/s).
    pub speed_scale: f64,
    /// The speed limit (m/s) and the largest particle speed reached.
    pub speed_limit: f64,
    /// See `speed_limit`.
    pub speed_max: f64,
    /// The step floor (s) and the smallest step taken (clipped last steps
    /// excepted).
    pub dt_floor: f64,
    /// See `dt_floor`.
    pub dt_min: f64,
    /// The energy limit (J/m, at the step it is checked) and the largest
    /// created energy.
    pub energy_limit: f64,
    /// See `energy_limit`.
    pub energy_excess_max: f64,
}

/// Watches a run's steps.
#[derive(Debug, Clone)]
pub struct Monitor {
    e0: Energy,
    /// `rho u^2 A / 2` (J/m), see [`ENERGY_FACTOR`].
    k_scale: f64,
    /// The verdict so far.
    pub verdict: Verdict,
}

impl Monitor {
    /// The limits of the case in `s` (at its start).
    pub fn of<const N: usize, const M: usize>(s: &Solver<N, M>) -> Monitor {
        let c = s.config();
        let g = ((c.physics.gx as f64).powi(2) + (c.physics.gy as f64).powi(2)).sqrt();
        let h = (c.domain.ymax - c.domain.ymin) as f64;
        let body = s
            .bodies()
            .iter()
            .map(|b| match b.spec.motion {
                mps_core::rigid::Motion::Forced { vx, vy } => {
                    ((vx as f64).powi(2) + (vy as f64).powi(2)).sqrt()
                }
                mps_core::rigid::Motion::Free { .. } => 0.0,
            })
            .fold(0.0, f64::max);
        let scale = (2.0 * g * h.max(0.0)).sqrt() + body + 0.1;
        let area = s.count(mps_core::Kind::Fluid) as f64 * (c.kernel.l0 as f64).powi(2);
        Monitor {
            e0: s.energy(),
            k_scale: 0.5 * c.physics.rho as f64 * scale * scale * area,
            verdict: Verdict {
                healthy: true,
                reason: None,
                speed_scale: scale,
                speed_limit: SPEED_FACTOR * scale,
                speed_max: 0.0,
                dt_floor: STEP_FLOOR * c.time.courant as f64 * c.kernel.l0 as f64 / scale,
                dt_min: f64::INFINITY,
                energy_limit: 0.0,
                energy_excess_max: f64::NEG_INFINITY,
            },
        }
    }

    /// Checks the step `r` just taken (`clipped`: the run's last step, cut
    /// to the end time, whose length says nothing); returns the reason
    /// when it is the first to cross a limit.
    pub fn check<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        r: &StepReport,
        clipped: bool,
    ) -> Option<String> {
        let v = &mut self.verdict;
        let e = s.energy();
        let excess = e.excess_over(&self.e0);
        let scale =
            self.e0.total().abs() + (e.work.forced - self.e0.work.forced).abs() + self.k_scale;
        let limit = ENERGY_FACTOR * scale;
        v.energy_excess_max = v.energy_excess_max.max(excess);
        let u = r.u_max as f64;
        v.speed_max = v.speed_max.max(u);
        if !clipped {
            v.dt_min = v.dt_min.min(r.dt as f64);
        }
        let why = if !(excess <= limit) {
            v.energy_limit = limit;
            Some(format!(
                "the scheme created {excess:.3e} J/m of energy by t = {:.6} s, more than {ENERGY_FACTOR} x the case's {scale:.3e} J/m (energy at the start, the forced bodies' work, and the water's at the case's speed scale)",
                r.time
            ))
        } else if !(u <= v.speed_limit) {
            Some(format!(
                "a particle moves at {u:.3e} m/s at t = {:.6} s, more than {SPEED_FACTOR} x the case's speed scale {:.3} m/s",
                r.time, v.speed_scale
            ))
        } else if !clipped && !((r.dt as f64) >= v.dt_floor) {
            Some(format!(
                "the step collapsed to {:.3e} s at t = {:.6} s, below {STEP_FLOOR} x the case's Courant step {:.3e} s",
                r.dt,
                r.time,
                v.dt_floor / STEP_FLOOR
            ))
        } else {
            None
        };
        if v.energy_limit == 0.0 {
            v.energy_limit = limit;
        }
        if why.is_some() && v.healthy {
            v.healthy = false;
            v.reason = why.clone();
            return why;
        }
        None
    }
}
