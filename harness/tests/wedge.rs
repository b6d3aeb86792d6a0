//! `harness wedge 30deg` from the repository's case file, cut short: the
//! report, the files, and the summary's references; and the case listed.

mod common;

use common::{assert_files, harness, harness_ok, stderr, stdout, Scratch};

#[test]
fn wedge_runs_and_writes_its_outputs() {
    let dir = Scratch::new("wedge");
    let cases = common::cases_dir();
    let cases = cases.to_str().unwrap();
    let so = harness_ok(
        dir.path(),
        &[
            "--cases",
            cases,
            "wedge",
            "30deg",
            "--end-time",
            "0.0012",
            "--out",
            "w",
        ],
    );
    assert!(so.contains("wedge_30deg: deadrise 30 deg"), "{so}");
    assert!(
        so.contains("peak Cp 6.90 (exact similarity solution"),
        "{so}"
    );
    assert!(so.contains("not reached: the run ends at"), "{so}");
    assert!(so.contains("tank confinement"), "{so}");
    let w = dir.path().join("w");
    assert_files(
        &w,
        &[
            "wedge.csv",
            "distribution.csv",
            "distribution.svg",
            "force.svg",
            "summary.json",
            "particles.pvd",
            "snapshots/entry.svg",
        ],
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(w.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["kind"], "wedge");
    assert_eq!(s["references"]["exact_peak_cp"], 6.9);
    let wagner = s["references"]["wagner_force_coefficient"]
        .as_f64()
        .unwrap();
    let want = std::f64::consts::PI.powi(3) / (4.0 * (30f64.to_radians().tan()).powi(2));
    assert!((wagner - want).abs() < 1e-9, "{wagner}");
    // The wedge has reached the water: its force is up.
    let csv = std::fs::read_to_string(w.join("wedge.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap_or(f64::NAN))
        .collect();
    assert!(last[3] > 0.0, "force {csv}");
    // The snapshot's outline is the wedge's (a hexagon).
    let svg = std::fs::read_to_string(w.join("snapshots/entry.svg")).unwrap();
    let poly = svg
        .lines()
        .find(|l| l.starts_with("<polygon class=\"o\""))
        .expect("an outline");
    assert_eq!(poly.matches(',').count(), 6, "{poly}");
}

#[test]
fn the_wedge_case_is_listed() {
    let dir = Scratch::new("wedge_list");
    let out = harness(
        dir.path(),
        &["--cases", common::cases_dir().to_str().unwrap(), "list"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("wedge  Water entry of a symmetric wedge"),
        "{}",
        stdout(&out)
    );
}
