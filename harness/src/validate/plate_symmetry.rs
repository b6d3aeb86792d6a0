//! The plate at 0 degrees: left-right symmetry of the pressure at the peak.

use super::{pass_fail, Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::analysis::symmetry::symmetry;
use std::fmt::Write as _;

/// Symmetry at 0 degrees: `|gauge(-L) - gauge(+L)|` at the peak, fraction of the peak.
pub const SYMMETRY_GAUGE_TOLERANCE: f64 = 0.01;
/// Symmetry at 0 degrees: largest mirror-pair difference, fraction of the peak.
pub const SYMMETRY_PAIR_TOLERANCE: f64 = 0.10;

/// The check: the plate at 0 degrees.
pub const CHECK: Check = Check::new(|| vec![RunKey::Plate(0.0)], judge);

/// The mirror asymmetry at the peak, of the gauges and of every pair: `plate_0deg_symmetry.svg`.
fn judge(inputs: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
    let p0 = runs.plate(0.0)?;
    let sym = symmetry(p0);
    if let Some(s) = &sym {
        let mirrored: Vec<(f64, f64)> =
            s.bottom_row.iter().rev().map(|&(x, p)| (-x, p)).collect();
        put(
            "plate_0deg_symmetry.svg",
            plot::xy_plot(
                &format!("Plate at 0 deg: bottom-row pressure at the peak (t = {:.5} s) and its mirror image", s.time),
                "x along the plate from its centre (m)",
                "pressure (Pa)",
                &[
                    ("P(x)".to_string(), Style::Line, s.bottom_row.clone()),
                    ("P(-x) (mirror image)".to_string(), Style::Dots, mirrored),
                ],
                true,
            )?,
        )?;
    }
    let (sg, sp) = sym
        .as_ref()
        .map(|s| {
            (
                s.gauge_difference.unwrap_or(f64::NAN) / s.peak,
                s.max_pair / s.peak,
            )
        })
        .unwrap_or((f64::NAN, f64::NAN));
    let ok = sg <= SYMMETRY_GAUGE_TOLERANCE && sp <= SYMMETRY_PAIR_TOLERANCE;
    let verdict = Verdict {
        what: "plate 0 deg mirror symmetry at the peak".into(),
        measured: format!(
            "gauges -L/+L {:.3} %, largest particle pair {:.2} % of the peak",
            100.0 * sg,
            100.0 * sp
        ),
        tolerance: format!(
            "gauges <= {:.0} %, pairs <= {:.0} %",
            100.0 * SYMMETRY_GAUGE_TOLERANCE,
            100.0 * SYMMETRY_PAIR_TOLERANCE
        ),
        pass: ok,
    };
    let mut st = String::new();
    if let Some(s) = &sym {
        let _ = writeln!(
            st,
            "peak {:.1} Pa at t = {:.5} s (Cp {:.1}); |gauge(-L) - gauge(+L)| = {:.2} Pa ({:.3} %); largest |P_k - P_mirror(k)| = {:.1} Pa ({:.2} %) between body particles {} and {}; bottom row only {:.1} Pa ({:.2} %)",
            s.peak,
            s.time,
            p0.cp(),
            s.gauge_difference.unwrap_or(f64::NAN),
            100.0 * sg,
            s.max_pair,
            100.0 * sp,
            s.pair.0,
            s.pair.1,
            s.max_bottom_pair,
            100.0 * s.max_bottom_pair / s.peak
        );
    } else {
        st.push_str("no pressure peak was recorded\n");
    }
    let body = format!(
        "## Plate at 0 degrees: left-right symmetry ({})\n\nThe flat plate is symmetric about its centre: body particle k = ky nx + kx mirrors ky nx + (nx - 1 - kx). At the step of the overall peak ({} s run):\n\n```text\n{st}```\n\nTolerances: gauges within {:.0} % and every mirror pair within {:.0} % of the peak: **{}**.\n\n![0-degree symmetry](plate_0deg_symmetry.svg)\n\n",
        pass_fail(ok),
        inputs.plate_end,
        100.0 * SYMMETRY_GAUGE_TOLERANCE,
        100.0 * SYMMETRY_PAIR_TOLERANCE,
        pass_fail(ok)
    );
    Ok(Section {
        verdicts: vec![verdict],
        body,
    })
}
