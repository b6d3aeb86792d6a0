//! The dam break's report: its surge front against Martin & Moyce (1952), as
//! text and figure (`harness dambreak` and the check of `harness validate`).

use crate::analysis::dam_break::{front_delay, FrontDeviation, DAM_BREAK_MAX_DELAY};
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::report::ppe_phrase;
use crate::run::validation::DamBreakRun;
use std::fmt::Write as _;

/// Nondimensional time `T = t sqrt(2g/a)` of the run.
pub fn t_of(run: &DamBreakRun, t: f64) -> f64 {
    t * (2.0 * run.g / run.a).sqrt()
}

/// Martin & Moyce's column width, 2.25 in (m): the scale of their gate delay.
pub const MARTIN_MOYCE_A: f64 = 2.25 * 0.0254;

/// "; R % with the data D late in T (M ms)": the best-fitting gate delay of
/// the data ([`front_delay`]), or nothing if none fits.
pub fn delay_phrase(run: &DamBreakRun, data: &[(f64, f64)], t_max: f64) -> String {
    match front_delay(&run.nondimensional(), data, t_max, DAM_BREAK_MAX_DELAY) {
        Some((dl, d)) => format!(
            "; {:.1} % with the data {:.3} late in T ({:.1} ms for the 2.25 in column)",
            d.rms_relative_percent,
            dl,
            1000.0 * dl / (2.0 * run.g / MARTIN_MOYCE_A).sqrt()
        ),
        None => String::new(),
    }
}

/// The dam-break report (text) and its figure.
pub fn dam_break_text(
    run: &DamBreakRun,
    dev: &Option<FrontDeviation>,
    delay: &str,
    t_max: f64,
) -> String {
    let c = &run.case;
    let l0 = c.config.kernel.l0 as f64;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "dam break: a = {:.4} m ({} x {} fluid particles at l0 = {:.4} mm), tank {:.4} m long; simulated {:.4} s (T = {:.3}) in {} steps ({:.1} s wall)",
        run.a,
        c.width,
        2 * c.width,
        l0 * 1e3,
        run.a * c.tank_widths as f64,
        run.stats.time,
        t_of(run, run.stats.time as f64),
        run.stats.steps,
        run.stats.wall_seconds
    );
    let _ = writeln!(
        o,
        "  front z: largest x of active fluid particles with y < {} l0 above the floor's wall layer, plus {} l0 (x = 0: first fluid column); Z = z/a, T = t sqrt(2g/a)",
        run.rule.band_l0, run.rule.offset_l0
    );
    let s = &run.stats;
    let _ = writeln!(
        o,
        "  {}",
        ppe_phrase(s.unconverged, s.max_iterations, s.out_of_domain)
    );
    let nd = run.nondimensional();
    let mut zs = String::new();
    for t in [1.0, 2.0, 2.5, 3.0] {
        if let Some(z) = crate::analysis::dam_break::interpolate(&nd, t) {
            let _ = write!(zs, " Z({t}) = {z:.3};");
        }
    }
    let _ = writeln!(o, "  MPS:{}", zs.trim_end_matches(';'));
    match dev {
        Some(d) => {
            let _ = writeln!(o, "      T   Z Martin & Moyce   Z MPS   deviation");
            for p in &d.points {
                let _ = writeln!(
                    o,
                    "  {:>5.3}   {:>14.3}   {:>5.3}   {:>+8.1}%",
                    p.0,
                    p.1,
                    p.2,
                    100.0 * (p.2 - p.1) / p.1
                );
            }
            let _ = writeln!(
                o,
                "  RMS deviation over the {} data point(s) with T <= {t_max}: {:.1} % relative, {:.3} absolute (in Z); mean {:+.1} % (MPS ahead when > 0){}",
                d.points.len(),
                d.rms_relative_percent,
                d.rms_absolute,
                d.mean_relative_percent,
                delay
            );
        }
        None => {
            let _ = writeln!(o, "  no data point with T <= {t_max} is inside the simulated range: no deviation computed");
        }
    }
    o
}

/// The dam break's figure: the front against Martin & Moyce.
pub fn dam_break_svg(run: &DamBreakRun, data: &[(f64, f64)]) -> Result<String, HarnessError> {
    let nd = run.nondimensional();
    let tmax = nd.last().map(|p| p.0).unwrap_or(1.0);
    let shown: Vec<(f64, f64)> = data.iter().copied().filter(|p| p.0 <= tmax + 0.5).collect();
    plot::xy_plot(
        &format!(
            "Dam break: surge front, MPS (a = {:.3} m, l0 = {:.3} mm) and Martin & Moyce (1952)",
            run.a,
            run.case.config.kernel.l0 * 1e3
        ),
        "T = t sqrt(2g/a)",
        "Z = z/a",
        &[
            ("MPS".to_string(), Style::Line, nd),
            (
                "Martin & Moyce (1952), n^2 = 2 (via pysph)".to_string(),
                Style::Points,
                shown,
            ),
        ],
        true,
    )
}
