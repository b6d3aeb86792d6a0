//! `harness hydrostatic`: the still tank's bottom pressure against `rho g h`.

use super::{one, say_outputs, Outputs};
use crate::casefile::HydrostaticSpec;
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::{prepare_parent, staged};
use crate::report::hydrostatic::{hydrostatic_svg, hydrostatic_text};
use crate::report::pretty;
use crate::run::job::shown;
use crate::run::validation::{hydrostatic_csv, run_hydrostatic, Snapshots};
use serde_json::json;
use std::path::Path;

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
    let (text, files) = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        let run = one(cli, name, end, move |slot, n| {
            run_hydrostatic(case, from, end, n, slot, Some(&snaps))
        })?;
        let mut put = Outputs::new(dir);
        put.write("profile.csv", hydrostatic_csv(&run).as_bytes())?;
        put.write("profile.svg", hydrostatic_svg(&run)?.as_bytes())?;
        let summary = json!({"case": name, "case_file": shown(&spec.path), "bottom_error_percent": run.bottom_error().map(|e| 100.0 * e),
            "speed_max_m_s": run.speed_max, "steps": run.stats.steps, "wall_s": run.stats.wall_seconds,
            "rows": run.rows.iter().map(|r| json!({"row": r.row, "y_m": r.y, "head_m": r.head, "p_mean_pa": r.mean, "rho_g_head_pa": r.reference})).collect::<Vec<_>>()});
        put.write("summary.json", pretty(&summary).as_bytes())?;
        put.by_the_run("particles.pvd");
        Ok((hydrostatic_text(&run), put.names))
    })?;
    say!("\n{}", text.trim_end());
    say_outputs(&out, &files);
    Ok(())
}
