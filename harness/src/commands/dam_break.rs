//! `harness dambreak`: the dam break against Martin & Moyce's front, with
//! its snapshot panel.

use super::{one, say_outputs, Outputs};
use crate::analysis::dam_break::{front_deviation, load_martin_moyce};
use crate::casefile::DamBreakSpec;
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::snapshot::{panel_svg, FrameLog, Shown};
use crate::output::{prepare_parent, staged, write_file};
use crate::report::dam_break::{dam_break_svg, dam_break_text, delay_phrase};
use crate::report::pretty;
use crate::run::job::shown;
use crate::run::validation::{dam_break_csv, run_dam_break, DamBreakRun, FrontRule, Snapshots};
use serde_json::json;
use std::path::Path;

/// `harness dambreak` / `harness run cases/dambreak.toml`.
pub fn dam_break_command(
    cli: &Cli,
    cases: &Path,
    spec: &DamBreakSpec,
    name: &str,
) -> Result<(), HarnessError> {
    let st = cli.settings(spec.settings);
    let data = load_martin_moyce(&cases.join("reference"))?;
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(name));
    prepare_parent(&out, crate::output::claim::Purpose::Case)?;
    let (case, rule, end) = (spec.case, FrontRule::of(spec), st.end_time);
    say!(
        "harness: dam break from {} -> {}",
        shown(&spec.path),
        shown(&out)
    );
    // Written in a staging folder, moved to `out` once complete.
    let (text, files) = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        // Frames at the times of (up to) six of the Martin & Moyce points
        // within the run, for the snapshot panel.
        let k = (2.0 * (-case.config.physics.gy) as f64 / case.a() as f64).sqrt();
        let times: Vec<f64> = data.iter().map(|p| p.0 / k).filter(|&t| t <= end).collect();
        let picked: Vec<f64> = (0..DAM_PANEL.min(times.len()))
            .map(|j| times[j * (times.len() - 1) / (DAM_PANEL.min(times.len()) - 1).max(1)])
            .collect();
        let frames = FrameLog::new(0.0, picked.clone());
        let run = one(cli, name, end, move |slot, n| {
            run_dam_break(case, rule, end, n, slot, Some(&snaps), frames)
        })?;
        let fig = dam_break_figure(name, &run, k, &picked)?;
        std::fs::create_dir_all(dir.join("snapshots"))
            .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
        write_file(&dir.join("snapshots").join("front.svg"), fig.as_bytes())?;
        let t_max = spec.file.analysis.compare_t_max;
        let dev = front_deviation(&run.nondimensional(), &data, t_max);
        let text = dam_break_text(&run, &dev, &delay_phrase(&run, &data, t_max), t_max);
        let mut put = Outputs::new(dir);
        put.write("front.csv", dam_break_csv(&run).as_bytes())?;
        put.write("front.svg", dam_break_svg(&run, &data)?.as_bytes())?;
        let summary = json!({
            "case": name, "case_file": shown(&spec.path), "a_m": run.a, "l0_m": case.config.kernel.l0,
            "particles": run.stats.counts.total(), "steps": run.stats.steps, "time_s": run.stats.time, "wall_s": run.stats.wall_seconds,
            "fluid_particles_out_of_domain": run.stats.out_of_domain, "fluid_lost_warning": run.stats.fluid_lost,
            "compare_t_max": t_max,
            "rms_relative_percent": dev.as_ref().map(|d| d.rms_relative_percent),
            "rms_absolute": dev.as_ref().map(|d| d.rms_absolute),
            "mean_relative_percent": dev.as_ref().map(|d| d.mean_relative_percent),
            "points": dev.as_ref().map(|d| d.points.iter().map(|p| json!({"T": p.0, "Z_data": p.1, "Z_mps": p.2})).collect::<Vec<_>>()),
        });
        put.write("summary.json", pretty(&summary).as_bytes())?;
        put.by_the_run("particles.pvd");
        Ok((text, put.names))
    })?;
    say!("\n{}", text.trim_end());
    say_outputs(&out, &files);
    say!(
        "  figure: {}; `harness view {}` writes a viewer",
        shown(&out.join("snapshots").join("front.svg")),
        shown(&out)
    );
    Ok(())
}

/// Instants of the dam break's snapshot panel.
const DAM_PANEL: usize = 6;

/// The dam break's panel: the recorded frames, each captioned with the
/// Martin & Moyce point nearest it in nondimensional time `T = t sqrt(2g/a)`
/// (`k = sqrt(2g/a)`; the frame is the first step at or after it).
fn dam_break_figure(
    name: &str,
    run: &DamBreakRun,
    k: f64,
    points: &[f64],
) -> Result<String, HarnessError> {
    let fs = &run.frames.frames;
    let shown: Vec<Shown> = fs
        .iter()
        .map(|f| {
            let t = f.time as f64;
            let near = points
                .iter()
                .copied()
                .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                .unwrap_or(t);
            Shown {
                frame: f,
                caption: format!(
                    "Martin & Moyce point at T = {:.3}; this step T = {:.3}",
                    near * k,
                    t * k
                ),
            }
        })
        .collect();
    let top = fs.iter().map(|f| f.p_max()).fold(0.0f32, f32::max);
    Ok(panel_svg(
        &format!("{name}: the collapsing column at the times of the Martin & Moyce data"),
        &shown,
        top,
    ))
}
