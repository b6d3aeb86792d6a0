//! The still tank's report: its bottom pressure against `rho g h`, as text
//! and figure (`harness hydrostatic` and the check of `harness validate`).

use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::run::validation::HydrostaticRun;
use std::fmt::Write as _;

/// The still-water report (text): the bottom row against `rho g h`, row by row.
pub fn hydrostatic_text(run: &HydrostaticRun) -> String {
    let c = &run.case;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "still water: {} x {} fluid particles at l0 = {:.3} mm (re = {} / {} l0, nu = {} m^2/s); simulated {:.3} s in {} steps ({:.1} s wall); mean over {} - {:.3} s",
        c.width,
        c.depth,
        c.config.kernel.l0 * 1e3,
        c.config.kernel.re_small,
        c.config.kernel.re_lap,
        c.config.physics.nu,
        run.stats.time,
        run.stats.steps,
        run.stats.wall_seconds,
        run.average_from,
        run.stats.time
    );
    let _ = writeln!(
        o,
        "  row   y (m)   head (m)   P mean (Pa)   rho g head (Pa)   error"
    );
    for r in &run.rows {
        let e = if r.reference > 0.0 {
            format!("{:+.2}%", 100.0 * (r.mean - r.reference) / r.reference)
        } else {
            "(surface)".into()
        };
        let _ = writeln!(
            o,
            "  {:>3}   {:>5.3}   {:>8.3}   {:>11.1}   {:>15.1}   {e}",
            r.row, r.y, r.head, r.mean, r.reference
        );
    }
    match run.bottom_error() {
        Some(e) => {
            let _ = writeln!(
                o,
                "  bottom row: {:+.2} % of rho g h; largest fluid speed in the window {:.4} m/s",
                100.0 * e,
                run.speed_max
            );
        }
        None => {
            let _ = writeln!(o, "  bottom row: no samples");
        }
    }
    o
}

/// The still-water figure: row means against `rho g head(j)`.
pub fn hydrostatic_svg(run: &HydrostaticRun) -> Result<String, HarnessError> {
    let mps: Vec<(f64, f64)> = run.rows.iter().map(|r| (r.mean, r.y)).collect();
    let refl: Vec<(f64, f64)> = run.rows.iter().map(|r| (r.reference, r.y)).collect();
    plot::xy_plot(
        &format!(
            "Still water: time-averaged pressure per row ({:.1}-{:.1} s) and rho g (h - y)",
            run.average_from, run.stats.time
        ),
        "pressure (Pa)",
        "row height y (m)",
        &[
            ("rho g head(j)".to_string(), Style::Line, refl),
            ("MPS, row mean".to_string(), Style::Points, mps),
        ],
        true,
    )
}
