//! The dam break: the surge front against Martin & Moyce (1952).

use super::{pass_fail, Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::analysis::dam_break::{front_deviation, DAM_BREAK_MAX_DELAY};
use crate::error::HarnessError;
use crate::report::dam_break::{dam_break_svg, dam_break_text, delay_phrase};
use crate::run::job::shown;
use crate::run::validation::dam_break_csv;

/// Tolerance of the dam-break front: relative RMS deviation (%) for T <= 3.
pub const DAM_BREAK_TOLERANCE_PERCENT: f64 = 10.0;

/// The check: the dam-break run against Martin & Moyce.
pub const CHECK: Check = Check::new(|| vec![RunKey::DamBreak], judge);

/// The front against Martin & Moyce within [`DAM_BREAK_TOLERANCE_PERCENT`]: `dambreak_front.csv` and `.svg`.
fn judge(inputs: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
    let dam = runs.dam_break()?;
    let data = &inputs.martin_moyce;
    let t_max = inputs.dam_break.file.analysis.compare_t_max;
    let dev = front_deviation(&dam.nondimensional(), data, t_max);
    put("dambreak_front.csv", dam_break_csv(dam))?;
    put("dambreak_front.svg", dam_break_svg(dam, data)?)?;
    let rms = dev
        .as_ref()
        .map(|d| d.rms_relative_percent)
        .unwrap_or(f64::NAN);
    let ok = rms <= DAM_BREAK_TOLERANCE_PERCENT;
    let delay_text = delay_phrase(dam, data, t_max);
    let verdict = Verdict {
        what: format!("dam-break front vs Martin & Moyce, T <= {t_max}"),
        measured: format!(
            "RMS {:.1} % ({:.3} in Z, mean {:+.1} %){delay_text}",
            rms,
            dev.as_ref().map(|d| d.rms_absolute).unwrap_or(f64::NAN),
            dev.as_ref()
                .map(|d| d.mean_relative_percent)
                .unwrap_or(f64::NAN),
        ),
        tolerance: format!("RMS <= {:.0} %", DAM_BREAK_TOLERANCE_PERCENT),
        pass: ok,
    };
    let body = format!(
        "## Dam break against Martin & Moyce (1952) ({})\n\nSurge front Z = z/a against T = t sqrt(2g/a) ({}); the MPS curve is interpolated linearly at the data's T. RMS deviation over T <= {t_max}: **{:.1} %** (tolerance {:.0} %): **{}**. A positive mean deviation means the simulated front runs ahead of the experiment. The experiment's gate was lifted by hand, so its front starts late by the gate's opening time, which the paper does not give: the delay in [0, {DAM_BREAK_MAX_DELAY}] of T that fits best{delay_text}.\n\n![dam-break front](dambreak_front.svg)\n\n```text\n{}```\n\n",
        pass_fail(ok),
        shown(&inputs.dam_break.path),
        rms,
        DAM_BREAK_TOLERANCE_PERCENT,
        pass_fail(ok),
        dam_break_text(dam, &dev, &delay_text, t_max)
    );
    Ok(Section {
        verdicts: vec![verdict],
        body,
    })
}
