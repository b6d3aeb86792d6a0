//! `harness hydrostatic`: the still tank's bottom pressure against `rho g h`,
//! its text and figure (also a section of `harness validate`).

use super::*;

/// Loads a still-water case file.
pub fn hydrostatic_file(path: &Path) -> Result<HydrostaticSpec, HarnessError> {
    match casefile::load_kind(path, "hydrostatic")? {
        CaseSpec::Hydrostatic(s) => Ok(s),
        _ => Err(HarnessError::input(format!(
            "{}: case.kind: expected `hydrostatic`",
            path.display()
        ))),
    }
}

pub(super) fn hydrostatic_text(run: &HydrostaticRun) -> String {
    let c = &run.case;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "still water: {} x {} fluid particles at l0 = {:.3} mm (re = {} / {} l0, nu = {} m^2/s); simulated {:.3} s in {} steps ({:.1} s wall); mean over {} - {:.3} s",
        c.width,
        c.depth,
        c.config.l0 * 1e3,
        c.config.re_small,
        c.config.re_lap,
        c.config.nu,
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

pub(super) fn hydrostatic_svg(run: &HydrostaticRun) -> Result<String, HarnessError> {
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

/// `harness hydrostatic` / `harness run cases/hydrostatic.toml`.
pub fn hydrostatic_command(
    cli: &Cli,
    spec: &HydrostaticSpec,
    name: &str,
) -> Result<(), HarnessError> {
    let st = cli.settings(spec.settings);
    let from = spec.file.analysis.average_from_s;
    if from >= st.end_time {
        return Err(HarnessError::input(format!(
            "--end-time {} s: must be after analysis.average_from_s = {from} s of {}",
            st.end_time,
            shown(&spec.path)
        )));
    }
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(name));
    prepare_parent(&out, crate::output::claim::Purpose::Case)?;
    say!(
        "harness: still water from {} -> {}",
        shown(&spec.path),
        shown(&out)
    );
    let (case, end) = (spec.case, st.end_time);
    // Written in a staging folder, moved to `out` once complete.
    let text = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        let run = one(cli, name, end, move |slot, n| {
            run_hydrostatic(case, from, end, n, slot, Some(&snaps))
        })?;
        write_file(&dir.join("profile.csv"), hydrostatic_csv(&run).as_bytes())?;
        write_file(&dir.join("profile.svg"), hydrostatic_svg(&run)?.as_bytes())?;
        let summary = json!({"case": name, "case_file": shown(&spec.path), "bottom_error_percent": run.bottom_error().map(|e| 100.0 * e),
            "speed_max_m_s": run.speed_max, "steps": run.stats.steps, "wall_s": run.stats.wall_seconds,
            "rows": run.rows.iter().map(|r| json!({"row": r.row, "y_m": r.y, "head_m": r.head, "p_mean_pa": r.mean, "rho_g_head_pa": r.reference})).collect::<Vec<_>>()});
        write_file(&dir.join("summary.json"), pretty(&summary).as_bytes())?;
        Ok(hydrostatic_text(&run))
    })?;
    say!("\n{}", text.trim_end());
    say!(
        "  outputs: {}, {}, {}, {}",
        shown(&out.join("profile.csv")),
        shown(&out.join("profile.svg")),
        shown(&out.join("summary.json")),
        shown(&out.join("particles.pvd"))
    );
    Ok(())
}
