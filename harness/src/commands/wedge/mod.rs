//! `harness wedge <deadrise>` (and `harness run cases/wedge.toml`): the
//! wedge benchmark, its report beside the references of
//! [`crate::analysis::wedge`], its files and figures; and the wedge's
//! section of `harness validate`.

use crate::analysis::converge::{scale_wedge, Variant};
use crate::analysis::wedge::{
    self, exact_peak_cp, force_series, instants, mlm_force_coefficient, Instant, Wagner,
    EXACT_SOURCE,
};
use crate::casefile::{check_wedge_case, core_error, WedgeFile, WedgeSpec};
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::output::snapshot::{panel_svg, Shown};
use crate::output::{prepare_parent, staged, write_file};
use crate::report::{num, pretty};
use crate::run::job::shown;
use crate::run::time_loop::Snapshots;
use crate::run::wedge::{build_check, run_wedge, WedgeRun};
use mps_core::cases::WedgeCase;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

mod checks;
mod report;

pub use checks::{converge_wedge, validate_section, VALIDATE_DEADRISE, WEDGE_VARIANTS};
use report::{distribution_csv, history_csv, pct};
pub use report::{distribution_svg, force_svg, wedge_report};

/// Tolerance of the wedge's peak Cp and force coefficient against their
/// references (the exact similarity peak; the modified Logvinovich force).
pub const WEDGE_TOLERANCE: f64 = 0.10;

/// The force coefficient is averaged from the step at which Wagner's
/// wetted half-width is this fraction of the wedge's (earlier the keel's
/// first few particle spacings dominate) to the last instant.
pub const FORCE_FROM: f64 = 0.3;

/// The case at `deadrise` (degrees) of `spec`, checked and built once (a
/// builder's error, e.g. a wedge wider than the tank, names the file's key
/// and exits 2 before anything is written).
pub fn checked_case(
    spec: &WedgeSpec,
    deadrise: f32,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    checked(spec, spec.file.case_at(deadrise), from_cli, name)
}

/// [`checked_case`] of a given case of `spec`'s file.
pub fn checked(
    spec: &WedgeSpec,
    case: WedgeCase,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    check_wedge_case(spec, &case, from_cli)?;
    build_check(case, name)?.map_err(|e| core_error(&spec.path, &spec.text, "wedge", &e, None))?;
    Ok(case)
}

/// The analysis instants `(fraction, t since contact)` of a case.
pub fn instants_of(file: &WedgeFile, case: &WedgeCase) -> Vec<(f64, f64)> {
    let t0 = WedgeFile::contact_time(case);
    file.analysis
        .instants_wetted_fraction
        .iter()
        .map(|&f| (f, WedgeFile::time_at(case, f) - t0))
        .collect()
}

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

/// The references of a case, for the report and the figures.
pub struct References {
    /// Wagner's solution.
    pub wagner: Wagner,
    /// Wagner's composite peak Cp and its position over the wetted half-width.
    pub wagner_peak: (f64, f64),
    /// Wagner's force coefficient.
    pub wagner_force: f64,
    /// The modified Logvinovich force coefficient.
    pub mlm_force: f64,
    /// The exact similarity peak, if tabulated at this angle.
    pub exact_peak: Option<f64>,
}

/// The references at the case's deadrise.
pub fn references(case: &WedgeCase) -> References {
    let tb = (case.deadrise_deg as f64).to_radians().tan();
    let wagner = Wagner {
        rho: case.config.rho as f64,
        v: case.velocity as f64,
        tan_beta: tb,
    };
    References {
        wagner,
        wagner_peak: wagner.peak(),
        wagner_force: wagner.force_coefficient(),
        mlm_force: mlm_force_coefficient(tb),
        exact_peak: exact_peak_cp(case.deadrise_deg as f64),
    }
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
        write_file(&dir.join("wedge.csv"), history_csv(&run).as_bytes())?;
        write_file(
            &dir.join("distribution.csv"),
            distribution_csv(&inst, tb).as_bytes(),
        )?;
        write_file(
            &dir.join("distribution.svg"),
            distribution_svg(&name, &inst, &r)?.as_bytes(),
        )?;
        write_file(
            &dir.join("force.svg"),
            force_svg(&name, &run, &r)?.as_bytes(),
        )?;
        write_file(&dir.join("summary.json"), pretty(&summary).as_bytes())?;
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
        write_file(
            &dir.join("snapshots").join("entry.svg"),
            panel_svg(
                &format!("{name}: the wedge at the analysis instants"),
                &shown_frames,
                top as f32,
            )
            .as_bytes(),
        )?;
        Ok((
            text,
            [
                "wedge.csv",
                "distribution.csv",
                "distribution.svg",
                "force.svg",
                "summary.json",
                "particles.pvd",
                "snapshots/entry.svg",
            ],
        ))
    })?;
    say!("\n{}", text.trim_end());
    say!(
        "  outputs: {}",
        files
            .iter()
            .map(|f| shown(&out.join(f)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
