//! The reference table: Wagner's Cp matches its formula, Table 2 is the
//! paper's, every row has a source, plot-only sources carry no numbers.

mod common;

use harness::analysis::reference::{split_csv, wagner_cp, Reference};

fn reference() -> Reference {
    Reference::load(&common::cases_dir().join("reference")).unwrap()
}

#[test]
fn wagner_rows_match_the_formula_at_every_angle() {
    let r = reference();
    let angles: Vec<f64> = r.cp.iter().map(|c| c.angle_deg).collect();
    assert_eq!(angles, (0..=10).map(|a| a as f64).collect::<Vec<_>>());
    for row in &r.cp {
        assert!(row.source.contains("Wagner"), "{row:?}");
        let w = wagner_cp(row.angle_deg);
        if row.angle_deg == 0.0 {
            assert!(
                row.cp.is_infinite() && w.is_infinite(),
                "Cp(0) must be written as inf"
            );
            assert!(row.note.contains("infinite"));
        } else {
            assert!(
                ((row.cp - w) / w).abs() < 1e-8,
                "{}: {} vs {}",
                row.angle_deg,
                row.cp,
                w
            );
        }
    }
    // 1 + pi^2 / (4 tan^2 10deg) by hand.
    let t = 10f64.to_radians().tan();
    assert!((wagner_cp(10.0) - (1.0 + 9.869604401089358 / (4.0 * t * t))).abs() < 1e-9);
    // Angles without a row fall back to the formula, marked as such.
    let c = r.cp_at(2.5);
    assert!((c.cp - wagner_cp(2.5)).abs() < 1e-9 && c.source.contains("no row"));
}

#[test]
fn table2_is_the_papers() {
    let r = reference();
    let rows: Vec<(f64, f64, f64)> = r.table2.iter().map(|t| (t.angle_deg, t.u, t.v)).collect();
    assert_eq!(
        rows,
        vec![
            (0.0, 0.0, -1.0261),
            (2.0, -0.3241, -1.0407),
            (8.0, -0.5846, -0.9589)
        ]
    );
    assert!(r.table2.iter().all(|t| t.source.contains("Table 2")));
    assert!(r.table2_at(5.0).is_none());
}

#[test]
fn plot_only_sources_have_no_numbers() {
    let r = reference();
    let sources: Vec<&str> = r.plot_only.iter().map(|p| p.source.as_str()).collect();
    assert!(sources.iter().any(|s| s.contains("fig. 11")), "{sources:?}");
    assert!(sources.iter().any(|s| s.contains("Chung")), "{sources:?}");
    assert!(r.plot_only.iter().all(|p| p.note.contains("not digitised")));
}

#[test]
fn every_csv_row_has_a_source() {
    for (f, col) in [("plate_cp.csv", 2usize), ("plate_table2.csv", 3)] {
        let text = std::fs::read_to_string(common::cases_dir().join("reference").join(f)).unwrap();
        for (k, line) in text.lines().enumerate().skip(1) {
            let fields = split_csv(line).unwrap();
            assert!(
                !fields[col].trim().is_empty(),
                "{f}:{} has no source",
                k + 1
            );
        }
    }
}

#[test]
fn csv_splitting() {
    assert_eq!(split_csv("a,\"b, c\",d").unwrap(), vec!["a", "b, c", "d"]);
    assert_eq!(split_csv("\"x\"\"y\",").unwrap(), vec!["x\"y", ""]);
    assert!(split_csv("\"open").is_err());
}
