//! `harness wedge <deadrise>` (and `harness run cases/wedge.toml`): the
//! wedge benchmark, its report beside the references of
//! [`crate::analysis::wedge`], its files and figures.

use super::{say_outputs, Outputs};
use crate::analysis::converge::{scale_wedge, Variant};
use crate::analysis::wedge::{instants, references, Instant};
use crate::casefile::{WedgeFile, WedgeSpec};
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::snapshot::{panel_svg, Shown};
use crate::output::{prepare_parent, staged, write_file};
use crate::report::wedge::{
    distribution_csv, distribution_svg, force_svg, history_csv, pct, wedge_report,
};
use crate::report::{num, pretty};
use crate::run::job::shown;
use crate::run::time_loop::Snapshots;
use crate::run::wedge::{checked, checked_case, instants_of, run_wedge, WedgeRun};
use mps_core::cases::WedgeCase;
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;

mod checks;

pub use checks::{converge_wedge, WEDGE_VARIANTS};

/// Runs `case` to `end` with the file's analysis (and snapshots).
pub fn run_case_of(
    cli: &Cli,
    file: &WedgeFile,
    case: WedgeCase,
    end: f64,
    name: &str,
    snaps: Option<Snapshots>,
) -> Result<WedgeRun, HarnessError> {
    let inst = instants_of(file, &case);
    let a = file.analysis.average_fraction;
    let contact = WedgeFile::contact_time(&case);
    crate::run::pool::run_single(
        name,
        end,
        crate::output::progress::Mode::detect(cli.quiet),
        move |slot, n| run_wedge(case, contact, &inst, a, end, n, slot, snaps.as_ref()),
    )
}

/// `harness wedge <deadrise>` / `harness run cases/wedge.toml`.
pub fn wedge_command(
    cli: &Cli,
    spec: &WedgeSpec,
    deadrise: f32,
    from_cli: bool,
) -> Result<(), HarnessError> {
    let name = format!("wedge_{}deg", crate::cli::angle_label(deadrise));
    let case = checked_case(spec, deadrise, from_cli, &name)?;
    let st = cli.settings(spec.file.settings(&case));
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&name));
    prepare_parent(&out, crate::output::claim::Purpose::Case)?;
    say!(
        "harness: wedge from {} -> {}: {} particles, end time {:.5} s (Wagner's wetted half-width {:.2} of the wedge's)",
        shown(&spec.path),
        shown(&out),
        case.need().total(),
        st.end_time,
        spec.file.analysis.end_wetted_fraction
    );
    let r = references(&case);
    let bin = spec.file.analysis.bin_l0;
    let file = spec.file.clone();
    let (text, files) = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        let run = run_case_of(cli, &file, case, st.end_time, &name, Some(snaps))?;
        let inst = instants(&run, bin);
        let (text, summary) = wedge_report(&name, &run, &inst, &r, bin);
        let tb = r.wagner.tan_beta;
        let mut put = Outputs::new(dir);
        put.write("wedge.csv", history_csv(&run).as_bytes())?;
        put.write("distribution.csv", distribution_csv(&inst, tb).as_bytes())?;
        put.write(
            "distribution.svg",
            distribution_svg(&name, &inst, &r)?.as_bytes(),
        )?;
        put.write("force.svg", force_svg(&name, &run, &r)?.as_bytes())?;
        put.write("summary.json", pretty(&summary).as_bytes())?;
        put.by_the_run("particles.pvd");
        std::fs::create_dir_all(dir.join("snapshots"))
            .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
        let shown_frames: Vec<Shown> = run
            .frames
            .frames
            .iter()
            .map(|f| Shown {
                frame: f,
                caption: format!(
                    "t = {:.2} ms after the keel's contact",
                    1e3 * (f.time as f64 - run.contact_time)
                ),
            })
            .collect();
        let top = inst.iter().map(|i| i.peak_cp).fold(0.0, f64::max)
            * 0.5
            * r.wagner.rho
            * r.wagner.v
            * r.wagner.v;
        let title = format!("{name}: the wedge at the analysis instants");
        let panel = panel_svg(&title, &shown_frames, top as f32);
        put.write("snapshots/entry.svg", panel.as_bytes())?;
        Ok((text, put.names))
    })?;
    say!("\n{}", text.trim_end());
    say_outputs(&out, &files);
    Ok(())
}
