//! References of the wedge benchmark: a symmetric rigid wedge of deadrise
//! `beta` entering calm water at a constant speed `V` (inviscid,
//! incompressible, no gravity, no air). The flow is self-similar, the only
//! length being `V t`, so every load is a number: the pressure coefficient
//! `Cp = p / (0.5 rho V^2)` as a function of `x / (V t)`, and the vertical
//! force coefficient `F / (rho V^3 t)`.
//!
//! - **Exact similarity solution** (Dobrovol'skaya 1969), as evaluated by
//!   Wang & Faltinsen (2017) and tabulated by Jain et al. (2022, J. Fluid
//!   Mech. 934, A26, table 1): the peak `Cp` only ([`exact_peak_cp`]); its
//!   position and force are not available here (Zhao & Faltinsen 1993 give
//!   them in tables that are not open).
//! - **Wagner (1932)**, the classic asymptotic solution ([`Wagner`]): the
//!   wetted half-width `c = pi V t / (2 tan beta)`, the outer pressure
//!   `rho V cdot c / sqrt(c^2 - x^2)`, Wagner's jet-root inner solution
//!   matched to it (the same inner solution as the one-sided plate of
//!   [`crate::analysis::wagner_plate`], with `delta = pi V^2 c / (8 cdot^2)`),
//!   the force `rho pi V c cdot`, i.e. `F / (rho V^3 t) = pi^3 / (4 tan^2 beta)`.
//! - **The modified Logvinovich model** (Korobkin 2004), derived here for
//!   the wedge ([`mlm_force_coefficient`]): Wagner's wetted width and
//!   potential on the body, but the full Bernoulli equation on the body
//!   surface, which for a wedge gives
//!   `p / (rho V^2) = (cdot/V) c / sqrt(c^2 - x^2) + cos^2(beta) (1/2 - tan(beta) x / sqrt(c^2 - x^2) - x^2 / (2 (c^2 - x^2)))`,
//!   integrated where it is positive. A better estimate of the nonlinear
//!   force than Wagner's (it keeps the terms Wagner drops), not the exact
//!   solution.

use crate::analysis::wagner_plate::inner_zeta;
use mps_core::cases::WedgeCase;
use std::f64::consts::PI;

/// The exact similarity solution's peak `Cp` (Jain et al. 2022, table 1,
/// EIM column, doubled to `p / (0.5 rho V^2)`): `(deadrise deg, Cp)`.
pub const EXACT_PEAK_CP: [(f64, f64); 5] = [
    (4.0, 501.4),
    (10.0, 77.70),
    (20.0, 17.74),
    (30.0, 6.90),
    (40.0, 3.26),
];

/// The source of [`EXACT_PEAK_CP`].
pub const EXACT_SOURCE: &str = "exact similarity solution (Dobrovol'skaya 1969) as evaluated by Wang & Faltinsen (2017), Jain et al. (2022) table 1";

/// The exact peak `Cp` at `beta_deg` if the table has that angle.
pub fn exact_peak_cp(beta_deg: f64) -> Option<f64> {
    EXACT_PEAK_CP
        .iter()
        .find(|(b, _)| (b - beta_deg).abs() < 1e-6)
        .map(|p| p.1)
}

/// Wagner's solution of the wedge at speed `v` and `tan(beta)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wagner {
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Entry speed (m/s).
    pub v: f64,
    /// `tan(beta)`.
    pub tan_beta: f64,
}

impl Wagner {
    /// The solution in water of density `rho` (kg/m^3) at speed `v` (m/s)
    /// and deadrise `deadrise_deg`.
    pub fn at(rho: f64, v: f64, deadrise_deg: f64) -> Wagner {
        Wagner {
            rho,
            v,
            tan_beta: deadrise_deg.to_radians().tan(),
        }
    }

    /// The solution of a wedge case.
    pub fn of(case: &WedgeCase) -> Wagner {
        let rho = case.config.physics.rho as f64;
        Wagner::at(rho, case.velocity as f64, case.deadrise_deg as f64)
    }

    /// `0.5 rho V^2` (Pa): the reference pressure of the wedge's Cp.
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.rho * self.v * self.v
    }

    /// `cdot = pi V / (2 tan beta)` (m/s).
    pub fn contact_speed(&self) -> f64 {
        PI * self.v / (2.0 * self.tan_beta)
    }
    /// Wetted half-width at `t` after the keel's contact (m).
    pub fn half_width(&self, t: f64) -> f64 {
        self.contact_speed() * t.max(0.0)
    }
    /// The jet-root thickness at wetted half-width `c`: matching the inner
    /// solution's far field `2 rho cdot^2 sqrt(delta / (pi (c - x)))` with
    /// the outer singularity `rho V cdot sqrt(c / (2 (c - x)))` gives
    /// `delta = pi V^2 c / (8 cdot^2)`.
    fn delta(&self, c: f64) -> f64 {
        let cd = self.contact_speed();
        PI * self.v * self.v * c / (8.0 * cd * cd)
    }
    /// The composite pressure at `x` (m from the keel, horizontal) when the
    /// wetted half-width is `c` (Pa): outer + inner - common.
    pub fn composite(&self, x: f64, c: f64) -> f64 {
        let x = x.abs();
        if c <= 0.0 {
            return 0.0;
        }
        let cd = self.contact_speed();
        let d = self.delta(c);
        let z = inner_zeta((x - c) * PI / d);
        let inner = 0.5 * self.rho * cd * cd * (1.0 - z * z);
        let outer_minus_common = if x < c {
            // rho V cdot (c / sqrt(c^2 - x^2) - sqrt(c / (2 (c - x)))).
            self.rho * self.v * cd * (c / (c * c - x * x).sqrt() - (c / (2.0 * (c - x))).sqrt())
        } else {
            0.0
        };
        inner + outer_minus_common
    }
    /// The composite peak: `Cp` and its position as a fraction of `c`
    /// (at the inner solution's stagnation point, `c - 8 delta / pi`).
    pub fn peak(&self) -> (f64, f64) {
        let c = 1.0;
        let x = c - 8.0 * self.delta(c) / PI;
        (self.composite(x, c) / self.dynamic_pressure(), x / c)
    }
    /// `F / (rho V^3 t) = pi^3 / (4 tan^2 beta)`.
    pub fn force_coefficient(&self) -> f64 {
        PI.powi(3) / (4.0 * self.tan_beta * self.tan_beta)
    }
}

/// `F / (rho V^3 t)` of the modified Logvinovich model for the wedge (see
/// the module docs), integrated up to where its pressure falls to zero.
pub fn mlm_force_coefficient(tan_beta: f64) -> f64 {
    let c = PI / (2.0 * tan_beta);
    let cos2 = 1.0 / (1.0 + tan_beta * tan_beta);
    let p = |x: f64| {
        let r = (c * c - x * x).sqrt();
        c * c / r + cos2 * (0.5 - tan_beta * x / r - 0.5 * x * x / (r * r))
    };
    // The zero near c by bisection (p > 0 at 0.5 c, < 0 just below c).
    let (mut lo, mut hi) = (0.5 * c, c * (1.0 - 1e-14));
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if p(m) > 0.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    let xs = lo;
    // x = c sin(theta) removes the 1/sqrt singularities of the first terms.
    let th = (xs / c).asin();
    let n = 200_000;
    let mut acc = 0.0;
    for i in 0..n {
        let t = (i as f64 + 0.5) / n as f64 * th;
        let x = c * t.sin();
        acc += p(x) * c * t.cos() * th / n as f64;
    }
    2.0 * acc
}

/// The measured distribution at one analysis instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Instant {
    /// Wagner's wetted half-width over the wedge's half-width at the instant.
    pub fraction: f64,
    /// The instant since the keel's contact (s).
    pub t: f64,
    /// Steps averaged (within the window).
    pub steps: usize,
    /// Bins along the face: `(x / (V t), mean Cp, samples)`; the mirror
    /// pairs of the two faces averaged.
    pub bins: Vec<(f64, f64, usize)>,
    /// The largest binned Cp and its `x / (V t)`.
    pub peak_cp: f64,
    /// See `peak_cp`.
    pub peak_xi: f64,
    /// The peak's position over Wagner's wetted half-width `pi V t / (2 tan beta)`.
    pub peak_over_wagner: f64,
    /// The measured wetted half-width in `x / (V t)`: the outermost bin whose
    /// Cp exceeds [`WETTED_FRACTION`] of the peak.
    pub wetted_xi: f64,
    /// The peak's position over the measured wetted half-width.
    pub peak_over_wetted: f64,
    /// `F / (rho V^3 t)` averaged over the window's steps.
    pub force_coefficient: f64,
    /// The largest one-step, one-pair Cp at the step nearest the instant
    /// (no averaging).
    pub raw_peak_cp: f64,
    /// Largest difference between the two faces' binned Cp, over the peak
    /// (the flow is symmetric).
    pub asymmetry: f64,
}

/// A bin counts as wetted when its Cp exceeds this fraction of the peak.
pub const WETTED_FRACTION: f64 = 0.05;

/// The instants of a wedge run, each averaged over its window in the
/// similarity variable `x / (V t)`, bins `bin_l0` spacings wide at the
/// instant.
pub fn instants(run: &crate::run::wedge::WedgeRun, bin_l0: f64) -> Vec<Instant> {
    let c = &run.case;
    let wagner = Wagner::of(c);
    let (rho, v, tb) = (wagner.rho, wagner.v, wagner.tan_beta);
    let q = wagner.dynamic_pressure();
    let l0 = c.config.kernel.l0 as f64;
    run.windows
        .iter()
        .map(|w| {
            let width = bin_l0 * l0 / (v * w.t);
            // Per bin: sum of the mean Cp, of the right and left faces', count.
            let mut bins: Vec<(f64, f64, f64, usize)> = Vec::new();
            let mut raw = (f64::INFINITY, 0.0f64);
            for s in &w.samples {
                let mut step_max = 0.0f64;
                for (k, x) in s.x.iter().enumerate() {
                    let (r, l) = (s.right[k] / q, s.left[k] / q);
                    let cp = 0.5 * (r + l);
                    step_max = step_max.max(cp);
                    let j = (x / (v * s.t) / width).floor();
                    if j >= 0.0 {
                        let j = j as usize;
                        if bins.len() <= j {
                            bins.resize(j + 1, (0.0, 0.0, 0.0, 0));
                        }
                        bins[j].0 += cp;
                        bins[j].1 += r;
                        bins[j].2 += l;
                        bins[j].3 += 1;
                    }
                }
                let dist = (s.t - w.t).abs();
                if dist < raw.0 {
                    raw = (dist, step_max);
                }
            }
            let asym_abs = bins
                .iter()
                .filter(|b| b.3 > 0)
                .map(|b| ((b.1 - b.2) / b.3 as f64).abs())
                .fold(0.0f64, f64::max);
            let bins: Vec<(f64, f64, usize)> = bins
                .iter()
                .enumerate()
                .filter(|(_, b)| b.3 > 0)
                .map(|(j, b)| ((j as f64 + 0.5) * width, b.0 / b.3 as f64, b.3))
                .collect();
            let (peak_xi, peak_cp) =
                bins.iter()
                    .fold((0.0, 0.0), |a, b| if b.1 > a.1 { (b.0, b.1) } else { a });
            let wetted_xi = bins
                .iter()
                .filter(|b| b.1 > WETTED_FRACTION * peak_cp)
                .map(|b| b.0 + 0.5 * width)
                .fold(0.0, f64::max);
            let (mut f, mut n) = (0.0, 0usize);
            for h in &run.history {
                let t = h.time - run.contact_time;
                if t >= w.t * (1.0 - w.a) && t <= w.t * (1.0 + w.a) && t > 0.0 {
                    f += h.fy / (rho * v * v * v * t);
                    n += 1;
                }
            }
            Instant {
                fraction: w.fraction,
                t: w.t,
                steps: w.samples.len(),
                peak_over_wagner: peak_xi * 2.0 * tb / PI,
                peak_over_wetted: if wetted_xi > 0.0 {
                    peak_xi / wetted_xi
                } else {
                    f64::NAN
                },
                bins,
                peak_cp,
                peak_xi,
                wetted_xi,
                force_coefficient: if n > 0 { f / n as f64 } else { f64::NAN },
                raw_peak_cp: raw.1,
                asymmetry: if peak_cp > 0.0 {
                    asym_abs / peak_cp
                } else {
                    0.0
                },
            }
        })
        .collect()
}

/// `(t since contact, F / (rho V^3 t))` of every step after the keel has
/// gone `l0` deep (earlier the coefficient divides by a tiny `t`).
pub fn force_series(run: &crate::run::wedge::WedgeRun) -> Vec<(f64, f64)> {
    let c = &run.case;
    let (rho, v) = (c.config.physics.rho as f64, c.velocity as f64);
    let t_min = c.config.kernel.l0 as f64 / v;
    run.history
        .iter()
        .map(|h| (h.time - run.contact_time, h.fy))
        .filter(|&(t, _)| t > t_min)
        .map(|(t, f)| (t, f / (rho * v * v * v * t)))
        .collect()
}

/// `F / (rho V^3 t)` averaged over the steps whose Wagner wetted
/// half-width is between `from` and `to` of the wedge's half-width (the
/// flow is self-similar there, so the mean is the coefficient, with the
/// particles' noise averaged out), and its standard deviation.
pub fn mean_force_coefficient(run: &crate::run::wedge::WedgeRun, from: f64, to: f64) -> (f64, f64) {
    let c = &run.case;
    let w = Wagner::of(c);
    let b = c.half_width() as f64;
    let vals: Vec<f64> = force_series(run)
        .into_iter()
        .filter(|&(t, _)| {
            let f = w.half_width(t) / b;
            f >= from && f <= to
        })
        .map(|p| p.1)
        .collect();
    if vals.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = vals.len() as f64;
    let m = vals.iter().sum::<f64>() / n;
    let sd = (vals.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n).sqrt();
    (m, sd)
}

/// The confinement of the case's tank at Wagner's wetted half-width `c`
/// (m): the added mass of a flat plate of half-width `c` centred in the
/// tank over its half-space value `pi rho c^2 / 2` (linear theory,
/// [`crate::analysis::wagner_plate::TankSolution`]), minus one.
pub fn confinement(case: &mps_core::cases::WedgeCase, c: f64) -> Option<f64> {
    use crate::analysis::wagner_plate::{TankGeometry, TankSolution};
    let l0 = case.config.kernel.l0 as f64;
    let width = case.tank.inner_width as f64 * l0;
    let g = TankGeometry {
        width,
        depth: case.fluid_ny as f64 * l0,
        edge: 0.5 * width + c,
        length: 2.0 * c,
    };
    let s = TankSolution::solve(g, (2.0 * c / 400.0).min(1e-4)).ok()?;
    Some(s.added_area() / (PI * c * c / 2.0) - 1.0)
}

/// The force coefficient is averaged from the step at which Wagner's
/// wetted half-width is this fraction of the wedge's (earlier the keel's
/// first few particle spacings dominate) to the last instant.
pub const FORCE_FROM: f64 = 0.3;

/// The references of a case, for the report and the figures.
pub struct References {
    /// Wagner's solution.
    pub wagner: Wagner,
    /// Wagner's composite peak Cp and its position over the wetted half-width.
    pub wagner_peak: (f64, f64),
    /// Wagner's force coefficient.
    pub wagner_force: f64,
    /// The modified Logvinovich force coefficient.
    pub mlm_force: f64,
    /// The exact similarity peak, if tabulated at this angle.
    pub exact_peak: Option<f64>,
}

/// The references at the case's deadrise.
pub fn references(case: &WedgeCase) -> References {
    let wagner = Wagner::of(case);
    References {
        wagner,
        wagner_peak: wagner.peak(),
        wagner_force: wagner.force_coefficient(),
        mlm_force: mlm_force_coefficient(wagner.tan_beta),
        exact_peak: exact_peak_cp(case.deadrise_deg as f64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(beta: f64) -> Wagner {
        Wagner::at(1000.0, 1.0, beta)
    }

    /// Wagner's composite peak is the inner solution's `(cdot/V)^2 =
    /// pi^2/(4 tan^2 beta)` (the "Wagner C^2" column of Jain et al. 2022)
    /// plus what the outer solution adds above its singular part there,
    /// `(cdot/V) sqrt((V/cdot)^2 / 2) / 2 = 1/(2 sqrt 2)` to leading order
    /// (0.35, a few per cent at 30 deg, less at small deadrise); it lies a
    /// distance `8 delta/pi` inside the wetted width.
    #[test]
    fn wagner_peak_is_c_squared() {
        let mut last = f64::INFINITY;
        for (beta, c2) in [(30.0f64, 7.40), (20.0, 18.63), (10.0, 79.36)] {
            let (cp, at) = w(beta).peak();
            println!("{beta} deg: Wagner composite peak Cp {cp:.3} at x/c = {at:.4}");
            let excess = cp - c2;
            assert!(
                (excess - 0.5 / 2f64.sqrt()).abs() < 0.05,
                "{beta}: {cp} against {c2}"
            );
            assert!(excess / c2 < last);
            last = excess / c2;
            let tb = beta.to_radians().tan();
            assert!((at - (1.0 - (2.0 * tb / PI).powi(2))).abs() < 1e-9);
        }
        // Far inside (many root thicknesses), the composite is the outer
        // pressure.
        let h = w(10.0);
        let outer = h.rho * h.v * h.contact_speed() * 1.0 / (1.0f64 - 0.25).sqrt();
        assert!((h.composite(0.5, 1.0) / outer - 1.0).abs() < 0.01);
    }

    /// The modified Logvinovich force lies below Wagner's and the gap grows
    /// with the deadrise (Wagner drops the nonlinear terms, whose share grows
    /// with tan beta); at small deadrise both agree.
    #[test]
    fn mlm_force_below_wagner() {
        let mut last = 1.0;
        for beta in [2.0f64, 10.0, 20.0, 30.0, 40.0] {
            let tb = beta.to_radians().tan();
            let r = mlm_force_coefficient(tb) / w(beta).force_coefficient();
            println!("{beta} deg: MLM / Wagner force {r:.4}");
            assert!(r < last, "{beta}: {r}");
            last = r;
        }
        let r2 = mlm_force_coefficient(2f64.to_radians().tan()) / w(2.0).force_coefficient();
        assert!(r2 > 0.96, "{r2}");
    }
}
