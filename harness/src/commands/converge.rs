//! `harness converge`: the spacing and step study of a case.

use super::say_outputs;
use crate::analysis::converge::{self, Study};
use crate::analysis::dam_break::load_martin_moyce;
use crate::casefile::{self, block_file, dam_break_file, plate_file};
use crate::cli::{Cli, ConvergeCase};
use crate::error::HarnessError;
use crate::output::progress::{hms, Mode};
use crate::output::{prepare_dir, write_file};
use crate::report::pretty;
use crate::run::validation::{self, FrontRule};
use crate::validate::{BLOCK_SHORT_END, PLATE_SHORT_END};
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// `harness converge <case>`.
pub fn converge_command(
    cli: &Cli,
    cases: &Path,
    which: ConvergeCase,
    angle: Option<f32>,
    density: Option<f32>,
) -> Result<(), HarnessError> {
    if angle.is_some() && !matches!(which, ConvergeCase::Plate | ConvergeCase::Wedge) {
        return Err(HarnessError::input(
            "converge: --angle applies to `converge plate` and `converge wedge` only",
        ));
    }
    if density.is_some() && which != ConvergeCase::Block {
        return Err(HarnessError::input(
            "converge: --density applies to `converge block` only",
        ));
    }
    let (study, title, end, name, note) = match which {
        ConvergeCase::Wedge => return crate::commands::wedge::converge_wedge(cli, cases, angle),
        ConvergeCase::Plate => {
            let spec = plate_file(&cases.join("plate.toml"))?;
            let a = angle.unwrap_or(2.0);
            let case = spec.file.case_at(a);
            casefile::check_plate_case(&spec.path, &spec.text, &case, angle.is_some())?;
            let end = cli.end_time.unwrap_or(PLATE_SHORT_END);
            (
                Study::Plate(case),
                format!("converge plate, alpha = {a} deg"),
                end,
                format!("converge_plate_{a}deg"),
                format!("end time {end} s: the Cp peaks come at 0.039-0.052 s, so it covers them"),
            )
        }
        ConvergeCase::Block => {
            let spec = block_file(&cases.join("block.toml"))?;
            let d = density.unwrap_or(2000.0);
            let case = spec.file.case_at(d);
            casefile::check_block(&spec, &case, density.is_some())?;
            let end = cli.end_time.unwrap_or(BLOCK_SHORT_END);
            (
                Study::Block(case, spec.analysis),
                format!("converge block, {d} kg/m^3"),
                end,
                format!("converge_block_{d}"),
                format!("end time {end} s: the impact peak comes at about 0.145 s"),
            )
        }
        ConvergeCase::Dambreak => {
            let spec = dam_break_file(&cases.join("dambreak.toml"))?;
            let data = load_martin_moyce(&cases.join("reference"))?;
            let end = cli.settings(spec.settings).end_time;
            let t_max = spec.file.analysis.compare_t_max;
            (
                Study::DamBreak(spec.case, FrontRule::of(&spec), t_max, data),
                "converge dambreak".to_string(),
                end,
                "converge_dambreak".to_string(),
                format!(
                    "end time {end} s; extra = RMS deviation from Martin & Moyce over T <= {t_max}"
                ),
            )
        }
    };
    study.check()?;
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&name));
    prepare_dir(
        &out,
        "output directory",
        crate::output::claim::Purpose::Converge,
    )?;
    say!(
        "harness: {title}: 5 runs, {} at a time; {note}",
        cli.threads().min(5)
    );
    for v in &converge::VARIANTS {
        let need = study.need(v);
        let cap = crate::sizes::fitting(need).map(|c| c.1).unwrap_or("?");
        say!(
            "  {:<11} {} ({need} particles, mps_core::Solver capacity {cap})",
            v.label,
            study.layout(v)
        );
    }
    let t0 = Instant::now();
    let results = validation::run_tasks(
        study.tasks(&name, end),
        cli.threads(),
        Mode::detect(cli.quiet),
    );
    let mut rows = Vec::new();
    for r in results {
        rows.push(r?);
    }
    let total = t0.elapsed().as_secs_f64();
    let (text, md, j) = converge::table(&title, &study, &rows, end);
    write_file(&out.join("converge.csv"), converge::csv(&rows).as_bytes())?;
    write_file(
        &out.join("converge.md"),
        format!("{title} ({note}); total {}\n\n{md}", hms(total)).as_bytes(),
    )?;
    write_file(
        &out.join("summary.json"),
        pretty(&json!({"converge": j, "note": note, "total_wall_s": total})).as_bytes(),
    )?;
    say!("\n{}", text.trim_end());
    say!(
        "  total wall time {} with --jobs {}",
        hms(total),
        cli.threads()
    );
    say_outputs(&out, &["converge.csv", "converge.md", "summary.json"]);
    Ok(())
}
