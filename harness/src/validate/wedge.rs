//! The wedge benchmark: for each deadrise, its peak Cp at each instant
//! against the exact similarity solution and its force coefficient against
//! the modified Logvinovich model (Wagner's beside both); writes
//! `wedge_<deg>_distribution.svg` and `wedge_<deg>_force.svg`.

use super::{Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::analysis::wedge::{self, instants, references, EXACT_SOURCE, FORCE_FROM};
use crate::error::HarnessError;
use crate::report::wedge::{distribution_svg, force_svg, pct, wedge_report};
use crate::run::wedge::WedgeRun;
use std::fmt::Write as _;

/// Deadrise angles of `harness validate`'s wedge benchmark (degrees).
pub const VALIDATE_DEADRISE: [f32; 2] = [30.0, 20.0];

/// Tolerance of the wedge's peak Cp and force coefficient against their
/// references (the exact similarity peak; the modified Logvinovich force).
pub const WEDGE_TOLERANCE: f64 = 0.10;

/// The check: the wedges at [`VALIDATE_DEADRISE`].
pub const CHECK: Check = Check::new(|| VALIDATE_DEADRISE.map(RunKey::Wedge).to_vec(), judge);

/// The wedges' section, from the runs of [`VALIDATE_DEADRISE`].
fn judge(inputs: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
    // The steeper wedge first.
    let mut deadrise = VALIDATE_DEADRISE;
    deadrise.sort_by(|a, b| b.total_cmp(a));
    let ws = deadrise
        .iter()
        .map(|d| runs.wedge(*d))
        .collect::<Result<Vec<_>, _>>()?;
    section(&ws, inputs.wedge.file.analysis.bin_l0, put)
}

/// The wedge's section of `harness validate`: for each run, its peak Cp
/// at each instant against the exact similarity solution and its force
/// coefficient against the modified Logvinovich model (Wagner's beside
/// both), within [`WEDGE_TOLERANCE`]; figures `wedge_<deg>_distribution.svg`
/// and `wedge_<deg>_force.svg`.
fn section(runs: &[&WedgeRun], bin_l0: f64, put: &Put) -> Result<Section, HarnessError> {
    let mut verdicts = Vec::new();
    let mut body = String::new();
    for run in runs {
        let c = &run.case;
        let name = format!("wedge_{}deg", crate::cli::angle_label(c.deadrise_deg));
        let inst = instants(run, bin_l0);
        let r = references(c);
        let (text, _) = wedge_report(&name, run, &inst, &r, bin_l0);
        put(
            &format!("{name}_distribution.svg"),
            distribution_svg(&name, &inst, &r)?,
        )?;
        put(&format!("{name}_force.svg"), force_svg(&name, run, &r)?)?;
        let pk: Vec<String> = inst
            .iter()
            .map(|i| match r.exact_peak {
                Some(e) => format!(
                    "{:.2} ({:+.1} %) at c_W = {:.1} B",
                    i.peak_cp,
                    pct(i.peak_cp, e),
                    i.fraction
                ),
                None => format!("{:.2} at c_W = {:.1} B", i.peak_cp, i.fraction),
            })
            .collect();
        let pk_ok = r.exact_peak.is_some_and(|e| {
            inst.iter()
                .all(|i| (i.peak_cp - e).abs() <= WEDGE_TOLERANCE * e)
        });
        verdicts.push(Verdict {
            what: format!(
                "wedge {} deg peak Cp vs the exact similarity solution",
                c.deadrise_deg
            ),
            measured: pk.join(", "),
            tolerance: format!(
                "exact {} within {:.0} %",
                r.exact_peak
                    .map(|e| format!("{e:.2}"))
                    .unwrap_or_else(|| "n/a".into()),
                100.0 * WEDGE_TOLERANCE
            ),
            pass: pk_ok,
        });
        let last = inst.iter().map(|i| i.fraction).fold(0.0, f64::max);
        let (fm, fsd) = wedge::mean_force_coefficient(run, FORCE_FROM, last);
        let fk = [format!(
            "{fm:.2} ({:+.1} %; mean over c_W = {FORCE_FROM}-{last} B, step-to-step spread {fsd:.2})",
            pct(fm, r.mlm_force)
        )];
        let f_ok = (fm - r.mlm_force).abs() <= WEDGE_TOLERANCE * r.mlm_force;
        verdicts.push(Verdict {
            what: format!(
                "wedge {} deg F/(rho V^3 t) vs the modified Logvinovich model",
                c.deadrise_deg
            ),
            measured: fk.join(", "),
            tolerance: format!(
                "{:.2} within {:.0} % (Wagner {:.2})",
                r.mlm_force,
                100.0 * WEDGE_TOLERANCE,
                r.wagner_force
            ),
            pass: f_ok,
        });
        let _ = writeln!(
            body,
            "## Wedge at {} deg against the similarity solution ({}, {})\n\nA symmetric wedge entering calm water at a constant speed, no gravity (`cases/wedge.toml`, `harness wedge {}deg`): the flow is self-similar, so Cp along the wedge against `x/(V t)` and `F/(rho V^3 t)` do not change in time while the jet root is on the faces. Peak Cp against the exact similarity solution ({EXACT_SOURCE}); the peak's position and the force have no exact value here (Zhao & Faltinsen 1993 tabulate them, not openly): the position is reported against Wagner's wetted half-width and the measured one, the force against the modified Logvinovich model (Korobkin 2004, derived in `harness::analysis::wedge`) and Wagner's `pi^3/(4 tan^2 beta)`. Tolerance {:.0} %.\n\n```text\n{}```\n\n![distribution](./{name}_distribution.svg)\n\n![force](./{name}_force.svg)\n",
            c.deadrise_deg,
            if pk_ok { "peak PASS" } else { "peak FAIL" },
            if f_ok { "force PASS" } else { "force FAIL" },
            crate::cli::angle_label(c.deadrise_deg),
            100.0 * WEDGE_TOLERANCE,
            text
        );
    }
    Ok(Section { verdicts, body })
}
