//! Still water: the bottom row's time-averaged pressure against `rho g h`.

use super::{pass_fail, Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::error::HarnessError;
use crate::report::hydrostatic::{hydrostatic_svg, hydrostatic_text};
use crate::run::job::shown;
use crate::run::validation::hydrostatic_csv;

/// Tolerance of the hydrostatic bottom pressure (fraction of `rho g h`, issue 9: 2 %).
pub const HYDROSTATIC_TOLERANCE: f64 = 0.02;

/// The check: the still-water run against `rho g h`.
pub const CHECK: Check = Check::new(|| vec![RunKey::Hydrostatic], judge);

/// The bottom row against `rho g h` within [`HYDROSTATIC_TOLERANCE`]: `hydrostatic_profile.csv` and `.svg`.
fn judge(inputs: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
    let hydro = runs.hydrostatic()?;
    put("hydrostatic_profile.csv", hydrostatic_csv(hydro))?;
    put("hydrostatic_profile.svg", hydrostatic_svg(hydro)?)?;
    let he = hydro.bottom_error().unwrap_or(f64::NAN);
    let ok = he.abs() <= HYDROSTATIC_TOLERANCE;
    let verdict = Verdict {
        what: "hydrostatic bottom-row pressure vs rho g h".into(),
        measured: format!("{:+.2} %", 100.0 * he),
        tolerance: format!("within {:.0} %", 100.0 * HYDROSTATIC_TOLERANCE),
        pass: ok,
    };
    let body = format!(
        "## Hydrostatic pressure ({})\n\nStill water ({}), time-averaged over {}-{:.2} s, row by row against `rho g head(j)`, `head(j) = (depth - 1/2 - j) l0` (each particle stands for an `l0` cell, so the surface is half a spacing above the top row).\nBottom row: **{:+.2} %** (tolerance {:.0} %): **{}**.\n\n![hydrostatic profile](hydrostatic_profile.svg)\n\n```text\n{}```\n\n",
        pass_fail(ok),
        shown(&inputs.hydrostatic.path),
        hydro.average_from,
        hydro.stats.time,
        100.0 * he,
        100.0 * HYDROSTATIC_TOLERANCE,
        pass_fail(ok),
        hydrostatic_text(hydro)
    );
    Ok(Section {
        verdicts: vec![verdict],
        body,
    })
}
