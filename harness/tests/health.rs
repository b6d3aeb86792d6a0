//! Issue 24, point 4: a blow-up is not a success. The paper's printed
//! scheme on a small tank with the plate 1 mm above the water creates
//! energy at once; with every linear solver the run stops with exit 1 and
//! one line, and writes no result; a case file that opts in keeps it going
//! and the summary, the row and `collect` say it was unhealthy.

mod common;

use common::{harness, harness_err, stderr, stdout, words, Scratch};
use std::path::Path;

/// The plate case with the printed scheme in a 70 x 30 tank, `solver` and
/// `allow` set.
fn printed_case(dir: &Path, solver: &str, allow: bool) {
    let cases = dir.join("cases");
    common::copy_references(&cases);
    let text = std::fs::read_to_string(common::cases_dir().join("plate.toml")).unwrap();
    let mut table = String::new();
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with('[') {
                table = l.to_string();
            }
            let key = l.split('=').next().unwrap_or("").trim();
            let set = |v: &str| format!("{key} = {v}");
            match (table.as_str(), key) {
                ("[pressure]", "operator") => set("\"laplacian\""),
                ("[pressure]", "gradient") => set("\"printed\""),
                ("[pressure]", "source") => set("{ density = { relaxation = 0.05 } }"),
                ("[linear_solver]", "kind") => set(&format!("\"{solver}\"")),
                ("[tank]", "inner_width_l0") => set("70"),
                ("[tank]", "side_height_l0") => set("40"),
                ("[fluid]", "nx") => set("70"),
                ("[fluid]", "ny") => set("30"),
                ("[plate]", "gap_m") => set("0.001"),
                ("[output]", "allow_unhealthy") => set(if allow { "true" } else { "false" }),
                _ => l.to_string(),
            }
        })
        .collect();
    std::fs::write(cases.join("plate.toml"), out.join("\n")).unwrap();
}

#[test]
fn a_blow_up_stops_with_an_error() {
    for solver in ["pcg_coarse", "pcg", "pcg_sgs", "jacobi"] {
        let d = Scratch::new("health");
        printed_case(d.path(), solver, false);
        let o = harness(
            d.path(),
            &words("--cases cases plate 4 --end-time 0.05 --out r"),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{solver}: {err}");
        let lines: Vec<&str> = err
            .lines()
            .filter(|l| l.starts_with("harness: error:"))
            .collect();
        assert_eq!(lines.len(), 1, "{solver}: {err}");
        assert!(
            lines[0].contains("unhealthy run, stopped"),
            "{solver}: {err}"
        );
        assert!(
            !d.path().join("r").exists() && !d.path().join("r.partial").exists(),
            "{solver}"
        );
    }
}

#[test]
fn an_opted_in_blow_up_is_reported_unhealthy() {
    let d = Scratch::new("health-allow");
    printed_case(d.path(), "pcg_coarse", true);
    let o = harness(
        d.path(),
        &words("--cases cases sweep plate --angles 4 --end-time 0.005 --out s"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("unhealthy run, kept going"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("UNHEALTHY"), "{}", stdout(&o));
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(d.path().join("s/plate_4deg/summary.json")).unwrap(),
    )
    .unwrap();
    let h = &s["run"]["health"];
    assert_eq!(h["healthy"], false, "{h}");
    assert!(h["reason"].as_str().unwrap().contains("created"), "{h}");
    let err = harness_err(d.path(), &words("collect s --out c"), 2);
    assert!(err.contains("the run was unhealthy"), "{err}");
    assert!(!d.path().join("c").exists());
}
