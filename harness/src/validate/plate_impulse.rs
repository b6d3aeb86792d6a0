//! The plate at 0 degrees: the pressure impulse of each gauge and of the
//! whole plate against potential flow for the same tank
//! ([`crate::analysis::impulse`]), the raw peak against the acoustic limit of
//! the solver's own compressibility, and the energy budget; writes
//! `plate_0deg_impulse.svg` and `plate_0deg_energy.svg`.

use super::{pass_fail, Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::analysis::impulse::{ImpulseProblem, Reference};
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use std::fmt::Write as _;

/// Pressure impulse: tolerance against potential flow (fraction).
pub const IMPULSE_TOLERANCE: f64 = 0.20;
/// Pressure impulse at 0 degrees: the window of `integral p dt` from the
/// contact (s). 2 ms is 1.6 `l0` of plate travel: the impulsive pulse and
/// not the quasi-steady penetration pressure after it.
pub const IMPULSE_WINDOW: f64 = 0.002;
/// Acoustic limit: Cp below `2 c / U` with `c = 1/sqrt(rho alpha)`.
pub const ACOUSTIC: &str = "Cp < 2c/U, c = 1/sqrt(rho alpha)";

/// The check: the plate at 0 degrees.
pub const CHECK: Check = Check::new(|| vec![RunKey::Plate(0.0)], judge);

/// The impulse, the acoustic limit and the energy budget at 0 degrees.
fn judge(_: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
    let p0 = runs.plate(0.0)?;
    let c = &p0.case;
    let problem = ImpulseProblem::for_plate(c);
    // The contact problem, and the same model once the plate has moved on
    // for the window (its momentum `m_a(U t) U`, the reference). 60 cells
    // per half-width: 0.5 mm, on which the plate's edges and the tank's
    // centre fall on cell faces.
    let contact = Reference::new(problem, 60);
    let sunk = ImpulseProblem {
        sunk: problem.u * IMPULSE_WINDOW,
        ..problem
    };
    let reference = Reference::new(sunk, 60);
    let (gi, fi) = p0.impulse(IMPULSE_WINDOW);
    let mut verdicts = Vec::new();
    let mut body = String::new();
    let mut table = String::from("| where | MPS (2 ms window) | potential flow at the contact | potential flow over the window | deviation from the window value |\n| --- | ---: | ---: | ---: | ---: |\n");
    let mut all_ok = true;
    let mut centre = (f64::NAN, f64::NAN);
    let mut pts = Vec::new();
    for (k, g) in p0.gauges.iter().enumerate() {
        let x = g.0 as f64;
        let r = reference.at(problem.x_c + x);
        let d = (gi[k] - r) / r;
        if x.abs() < 1e-9 {
            centre = (gi[k], d);
        }
        all_ok &= d.abs() <= IMPULSE_TOLERANCE;
        pts.push((x, gi[k]));
        let _ = writeln!(
            table,
            "| gauge {k} (x = {x:+.3} m) | {:.2} Pa s | {:.2} Pa s | {r:.2} Pa s | {:+.1} % |",
            gi[k],
            contact.at(problem.x_c + x),
            100.0 * d
        );
    }
    let fr = reference.plate_total();
    let fd = (fi - fr) / fr;
    all_ok &= fd.abs() <= IMPULSE_TOLERANCE;
    let _ = writeln!(
        table,
        "| whole plate (force) | {fi:.3} N s/m | {:.3} N s/m | {fr:.3} N s/m | {:+.1} % |",
        contact.plate_total(),
        100.0 * fd
    );
    verdicts.push(Verdict {
        what: "plate 0 deg pressure impulse vs potential flow".into(),
        measured: format!(
            "centre {:+.1} %, plate {:+.1} %",
            100.0 * centre.1,
            100.0 * fd
        ),
        tolerance: format!("within {:.0} %", 100.0 * IMPULSE_TOLERANCE),
        pass: all_ok,
    });
    // The acoustic limit of the solver's own compressibility.
    let alpha = c.config.pressure.compressibility as f64;
    let cp_ac = if alpha > 0.0 {
        2.0 / (c.config.physics.rho as f64 * alpha).sqrt() / c.velocity as f64
    } else {
        f64::INFINITY
    };
    let raw = p0.raw_cp();
    let ac_ok = raw < cp_ac;
    verdicts.push(Verdict {
        what: "plate 0 deg raw peak vs the acoustic limit".into(),
        measured: format!("raw Cp {raw:.1} (transducer {:.1})", p0.cp()),
        tolerance: format!("{ACOUSTIC} = {cp_ac:.0}"),
        pass: ac_ok,
    });
    // Energy.
    let (ex, ext) = p0.energy_excess();
    let e0 = p0.history.first().map(|h| h.energy).unwrap_or_default();
    let w = p0.forced_work();
    let e_ok = ex <= super::plate_energy::allowed(w);
    verdicts.push(Verdict {
        what: "plate 0 deg energy created (E - E0 - W_plate)".into(),
        measured: format!("largest {ex:+.4} J/m at {ext:.4} s (W_plate {w:.3} J/m)"),
        tolerance: super::plate_energy::TOLERANCE.into(),
        pass: e_ok,
    });
    let xs: Vec<f64> = (0..=120)
        .map(|i| -problem.b + 2.0 * problem.b * i as f64 / 120.0)
        .collect();
    put(
        "plate_0deg_impulse.svg",
        plot::xy_plot(
            "Plate at 0 deg: pressure impulse along the plate",
            "x along the plate from its centre (m)",
            "pressure impulse (Pa s)",
            &[
                (
                    "potential flow, this tank, over the window".to_string(),
                    Style::Line,
                    xs.iter()
                        .map(|&x| (x, reference.at(problem.x_c + x)))
                        .collect(),
                ),
                (
                    "potential flow, this tank, at the contact".to_string(),
                    Style::Line,
                    xs.iter()
                        .map(|&x| (x, contact.at(problem.x_c + x)))
                        .collect(),
                ),
                (
                    "potential flow, half-space".to_string(),
                    Style::Dots,
                    xs.iter()
                        .map(|&x| {
                            (
                                x,
                                crate::analysis::impulse::half_space(
                                    problem.rho,
                                    problem.u,
                                    problem.b,
                                    x,
                                ),
                            )
                        })
                        .collect(),
                ),
                (
                    "MPS gauges, 2 ms from contact".to_string(),
                    Style::Points,
                    pts,
                ),
            ],
            true,
        )?,
    )?;
    let t: Vec<f64> = p0.history.iter().map(|h| h.time).collect();
    let series = |f: &dyn Fn(&mps_core::Energy) -> f64| -> Vec<(f64, f64)> {
        t.iter()
            .zip(&p0.history)
            .map(|(t, h)| (*t, f(&h.energy)))
            .collect()
    };
    put(
        "plate_0deg_energy.svg",
        plot::xy_plot(
            "Plate at 0 deg: energy budget of the water (J/m, from the start)",
            "time (s)",
            "energy (J/m)",
            &[
                (
                    "kinetic".to_string(),
                    Style::Line,
                    series(&|e| e.fluid_kinetic),
                ),
                (
                    "kinetic + potential - start".to_string(),
                    Style::Line,
                    series(&|e| e.total() - e0.total()),
                ),
                (
                    "work of the plate".to_string(),
                    Style::Dots,
                    series(&|e| e.work.forced - e0.work.forced),
                ),
                (
                    "created: E - E0 - W".to_string(),
                    Style::Line,
                    series(&|e| e.excess_over(&e0)),
                ),
            ],
            false,
        )?,
    )?;
    let _ = writeln!(
    body,
    "## Plate at 0 degrees: pressure impulse, acoustic limit, energy ({})\n\nThe pressure impulse `integral p dt` over {} ms from the contact (the first step whose plate force exceeds 5 % of its largest) against potential flow for the same tank (Laplace's equation for the impulse, zero on the free surface, `rho U` on the wetted plate; `harness::analysis::impulse`, finite volumes extrapolated to zero cell size; the half-space closed form `rho U sqrt(b^2 - x^2)` for scale). The plate moves on at `U` during the window: the reference is the same linear model with the plate sunk `U t` = {:.2} mm (rounded to whole cells; its momentum `m_a(U t) U`, von Karman's added-mass argument), the contact value beside it. Contact at {:.5} s. Tolerance {:.0} %.\n\n{table}\n![pressure impulse](plate_0deg_impulse.svg)\n\nRaw one-particle peak Cp {raw:.1} (transducer Cp {:.1}) against the acoustic limit {ACOUSTIC} = {cp_ac:.0}: **{}**. Energy: largest `E - E0 - W_plate` {ex:+.4} J/m at {ext:.4} s, with the plate's work {w:.3} J/m: **{}**.\n\n![energy budget](plate_0deg_energy.svg)\n",
    pass_fail(all_ok),
    1000.0 * IMPULSE_WINDOW,
    1000.0 * sunk.sunk,
    p0.contact_time(),
    100.0 * IMPULSE_TOLERANCE,
    p0.cp(),
    pass_fail(ac_ok),
    pass_fail(e_ok)
);
    Ok(Section { verdicts, body })
}
