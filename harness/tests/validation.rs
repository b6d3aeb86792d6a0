//! Issue 6: the dam-break and still-water case files against the core's
//! builders, short end-to-end runs of both, and the `converge` command line
//! (parsing and bad input).

mod common;

use common::{harness, harness_err, harness_ok, replace_lines, stderr, tree, words, Scratch};
use harness::casefile::CaseSpec;
use harness::cli::{Cli, Command, ConvergeCase};
use mps_core::cases::{DamBreakCase, HydrostaticCase};
use std::path::Path;

/// A fresh scratch folder `tag` with the validation case files and the
/// reference data copied into its `cases`.
fn validation_scratch(tag: &str) -> Scratch {
    let dir = Scratch::new(tag);
    let dst = dir.path().join("cases");
    let src = common::cases_dir();
    std::fs::create_dir_all(dst.join("reference")).unwrap();
    for f in [
        "dambreak.toml",
        "hydrostatic.toml",
        "plate.toml",
        "block.toml",
    ] {
        std::fs::copy(src.join(f), dst.join(f)).unwrap();
    }
    for f in [
        "dambreak_martin_moyce.csv",
        "plate_cp.csv",
        "plate_table2.csv",
    ] {
        std::fs::copy(src.join("reference").join(f), dst.join("reference").join(f)).unwrap();
    }
    dir
}

fn edit(path: &Path, prefix: &str, line: &str) {
    let t = std::fs::read_to_string(path).unwrap();
    let n = replace_lines(&t, |l| l.starts_with(prefix), line) + "\n";
    assert_ne!(n, t, "edit of `{prefix}` changed nothing");
    std::fs::write(path, n).unwrap();
}

fn csv_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

#[test]
fn dambreak_file_equals_the_standard_case() {
    let spec = common::shipped_case!("dambreak.toml", CaseSpec::DamBreak);
    assert_eq!(spec.case, DamBreakCase::standard());
    assert_eq!(spec.file.analysis.front_band_l0, 2.0);
    assert_eq!(spec.file.analysis.front_offset_l0, 0.5);
    assert_eq!(spec.file.analysis.compare_t_max, 3.0);
    // The end time reaches T = 3.2 at a = 0.1 m.
    let t = spec.settings.end_time * (2.0 * 9.81 / 0.1f64).sqrt();
    assert!((3.2..3.3).contains(&t), "T_end = {t}");
}

#[test]
fn hydrostatic_file_equals_the_standard_case() {
    let spec = common::shipped_case!("hydrostatic.toml", CaseSpec::Hydrostatic);
    assert_eq!(spec.case, HydrostaticCase::standard());
    assert_eq!(spec.file.analysis.average_from_s, 2.0);
    assert_eq!(spec.settings.end_time, 3.0);
}

#[test]
fn martin_moyce_data_load() {
    let d = harness::analysis::dam_break::load_martin_moyce(&common::cases_dir().join("reference"))
        .unwrap();
    assert_eq!(d.len(), 15);
    assert_eq!(d[0], (0.832, 1.217));
    assert_eq!(d[14], (9.237, 13.970));
    assert_eq!(d.iter().filter(|p| p.0 <= 3.0).count(), 4);
}

#[test]
fn short_dam_break_run_end_to_end() {
    let dir = validation_scratch("dambreak");
    // T = 0.07 * 14.007 = 0.98: covers the first data point (T = 0.832).
    let so = harness_ok(
        dir.path(),
        &words("dambreak --end-time 0.07 --output-interval 0.05 --out run --quiet"),
    );
    assert!(so.contains("20 x 40 fluid particles"), "{so}");
    assert!(
        so.contains("RMS deviation over the 1 data point(s) with T <= 3"),
        "{so}"
    );
    let files = tree(&dir.path().join("run"));
    for f in [
        "front.csv",
        "front.svg",
        "summary.json",
        "particles.pvd",
        "vtk/particles_00000.vtu",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} missing: {files:?}");
    }
    let rows = csv_rows(&dir.path().join("run/front.csv"));
    // t = 0: the column's edge, Z = 19.5 l0 / 20 l0.
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[0][3] - 0.975).abs() < 1e-6, "{:?}", rows[0]);
    let last = rows.last().unwrap();
    assert!(
        last[0] >= 0.07 && last[3] > 1.1,
        "the front did not move: {last:?}"
    );
    // The deviation in summary.json is the front's value at T = 0.832,
    // interpolated from the CSV, against Z = 1.217.
    let k = rows.iter().position(|r| r[2] >= 0.832).unwrap();
    let (a, b) = (&rows[k - 1], &rows[k]);
    let z = a[3] + (b[3] - a[3]) * (0.832 - a[2]) / (b[2] - a[2]);
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("run/summary.json")).unwrap(),
    )
    .unwrap();
    let rms = s["rms_relative_percent"].as_f64().unwrap();
    let expect = 100.0 * ((z - 1.217) / 1.217f64).abs();
    assert!(
        (rms - expect).abs() < 1e-3 * expect.max(1.0),
        "rms {rms} vs {expect}"
    );
}

#[test]
fn short_hydrostatic_run_end_to_end() {
    let dir = validation_scratch("hydro");
    let cases = dir.path().join("cases");
    edit(
        &cases.join("hydrostatic.toml"),
        "average_from_s",
        "average_from_s = 0.15",
    );
    let so = harness_ok(
        dir.path(),
        &words("hydrostatic --end-time 0.25 --output-interval 0.1 --out run --quiet"),
    );
    assert!(so.contains("bottom row:"), "{so}");
    let rows = csv_rows(&dir.path().join("run/profile.csv"));
    assert_eq!(rows.len(), 20);
    // Row 0 has the head 19.5 l0 = 0.195 m (the surface is half a spacing
    // above the top row), the top row l0/2.
    assert!(
        (rows[0][2] - 0.195).abs() < 1e-6 && (rows[19][2] - 0.005).abs() < 1e-6,
        "{rows:?}"
    );
    for r in &rows {
        assert!(r[3].is_finite() && r[6] > 0.0, "row without samples: {r:?}");
    }
    // Pressure grows with depth and the bottom is within 50 % of rho g h
    // after a quarter second.
    assert!(
        rows[0][3] > rows[10][3] && rows[10][3] > rows[18][3],
        "{rows:?}"
    );
    assert!((rows[0][3] / rows[0][4] - 1.0).abs() < 0.5, "{:?}", rows[0]);
    assert!(tree(&dir.path().join("run"))
        .iter()
        .any(|f| f == "profile.svg"));
}

#[test]
fn hydrostatic_end_before_the_window_is_bad_input() {
    let dir = validation_scratch("hydro-bad");
    let err = harness_err(
        dir.path(),
        &words("hydrostatic --end-time 1.0 --out run"),
        2,
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("average_from_s"), "{err}");
    assert!(!dir.path().join("run").exists());
}

#[test]
fn bad_dambreak_file_names_its_key() {
    let dir = validation_scratch("db-bad");
    let cases = dir.path().join("cases");
    edit(&cases.join("dambreak.toml"), "width = ", "width = 1");
    let out = harness(dir.path(), &["dambreak", "--out", "run"]);
    let se = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{se}");
    assert_eq!(se.lines().count(), 1, "{se}");
    assert!(
        se.contains("dambreak.toml:") && se.contains("column.width: must be >= 2"),
        "{se}"
    );
    assert!(!dir.path().join("run").exists());
}

fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
    use clap::Parser;
    Cli::try_parse_from(std::iter::once("harness").chain(args.iter().copied()))
}

#[test]
fn converge_arguments_parse() {
    let c = parse(&["converge", "plate", "--angle", "3deg", "--jobs", "2"]).unwrap();
    assert_eq!(
        c.command,
        Command::Converge {
            case: ConvergeCase::Plate,
            angle: Some(3.0),
            density: None
        }
    );
    assert_eq!(c.jobs.map(|j| j.get()), Some(2));
    let c = parse(&["converge", "block", "--density", "500", "--end-time", "0.2"]).unwrap();
    assert_eq!(
        c.command,
        Command::Converge {
            case: ConvergeCase::Block,
            angle: None,
            density: Some(500.0)
        }
    );
    assert_eq!(c.end_time, Some(0.2));
    let c = parse(&["converge", "dambreak"]).unwrap();
    assert_eq!(
        c.command,
        Command::Converge {
            case: ConvergeCase::Dambreak,
            angle: None,
            density: None
        }
    );
    assert!(parse(&["converge"]).is_err());
    assert!(parse(&["converge", "plate", "--angle", "50"]).is_err());
    assert!(parse(&["converge", "block", "--density", "all"]).is_err());
    assert!(parse(&["converge", "block", "--density", "-3"]).is_err());
    assert_eq!(parse(&["validate"]).unwrap().command, Command::Validate);
}

#[test]
fn converge_bad_input_exits_2_with_one_line_and_no_files() {
    for args in [
        &["converge", "boat"][..],
        &["converge"][..],
        &["converge", "plate", "--density", "1000"][..],
        &["converge", "block", "--angle", "2"][..],
        &["converge", "plate", "--angle", "91"][..],
    ] {
        let dir = validation_scratch("conv-bad");
        let mut a: Vec<&str> = args.to_vec();
        a.extend_from_slice(&["--out", "run"]);
        let out = harness(dir.path(), &a);
        let se = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {se}");
        if args.len() > 1 {
            assert_eq!(se.trim_end().lines().count(), 1, "{args:?}: {se}");
            assert!(se.starts_with("harness: error: "), "{args:?}: {se}");
        }
        assert!(!dir.path().join("run").exists(), "{args:?} left files");
        assert_eq!(
            tree(dir.path())
                .iter()
                .filter(|f| !f.starts_with("cases"))
                .count(),
            0,
            "{args:?}"
        );
    }
    // The unknown case is named.
    let dir = Scratch::new("conv-boat");
    let out = harness(dir.path(), &["converge", "boat"]);
    assert!(stderr(&out).contains("boat"), "{}", stderr(&out));
}
