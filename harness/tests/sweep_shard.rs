//! `harness sweep plate --shard K/N` and `harness collect DIR...`: the
//! shards of a sweep, collected, give the table of the whole sweep; bad
//! shards and bad folders are input errors that write nothing.

mod common;

use common::harness_ok as ok;
use common::{copy_cases, csv_cells, csv_column, one_line_error, stderr, tree, words, Scratch};
use serde_json::Value;
use std::path::Path;

const TABLE: [&str; 3] = ["cp_vs_angle.csv", "cp_vs_angle.svg", "summary.json"];

/// The repository's cases in `dir/cases`, with the plate 1 mm above the
/// water (instead of 3 cm) so that it hits the water within a short run.
fn near_plate_cases(dir: &Path) {
    let cases = dir.join("cases");
    copy_cases(&cases);
    let p = cases.join("plate.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("\ngap_m = 0.03 "), "plate.toml's gap line");
    std::fs::write(&p, text.replace("\ngap_m = 0.03 ", "\ngap_m = 0.001")).unwrap();
}

/// Runs the harness in `dir`, asserts exit 2 with every one of `wants` in
/// its one-line error, and returns that line.
fn input_error(dir: &Path, args: &[&str], wants: &[&str]) -> String {
    stderr(&one_line_error(dir, args, 2, wants))
}

/// The printed sweep table: from its title to before its outputs line.
fn table_block(so: &str) -> String {
    let lines: Vec<&str> = so.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("plate sweep: Cp"))
        .unwrap_or_else(|| panic!("no sweep table in: {so}"));
    let len = lines[start..]
        .iter()
        .position(|l| l.starts_with("  outputs:"))
        .unwrap_or_else(|| panic!("no outputs line after the table: {so}"));
    lines[start..start + len].join("\n")
}

fn json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A sweep's summary.json without its wall times and output paths, and
/// the wall times by case.
fn summary_parts(p: &Path) -> (Value, Vec<(String, f64)>) {
    let mut v = json(p);
    v.as_object_mut().unwrap().remove("outputs").unwrap();
    let mut walls = Vec::new();
    for r in v["result"]["rows"].as_array_mut().unwrap() {
        let w = r.as_object_mut().unwrap().remove("wall_seconds").unwrap();
        walls.push((r["case"].as_str().unwrap().to_string(), w.as_f64().unwrap()));
    }
    (v, walls)
}

/// The files of `dir` (not below it), sorted, but for the harness's own
/// marker (checked on its own).
fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != ".harness-result")
        .collect();
    v.sort();
    v
}

#[test]
fn two_shards_collected_give_the_whole_sweeps_table() {
    let dir = Scratch::new("shard");
    let d = dir.path();
    near_plate_cases(d);
    let run = ["sweep", "plate", "--angles", "4,0,2", "--end-time", "0.002"];
    let with = |extra: &[&'static str]| -> Vec<&str> {
        run.iter().chain(extra).copied().collect::<Vec<&str>>()
    };
    let whole_out = ok(d, &with(&["--jobs", "2", "--out", "whole"]));
    // Round robin over the list as given: positions 1 and 3 (4 and 2 deg)
    // to shard 1, position 2 (0 deg) to shard 2.
    let s1_out = ok(d, &with(&["--jobs", "2", "--shard", "1/2", "--out", "s1"]));
    let s2_out = ok(d, &with(&["--shard", "2/2", "--out", "s2"]));
    // Each folder the harness made says what it is: a group, its cases.
    let marker = |p: &str| std::fs::read_to_string(d.join(p).join(".harness-result")).unwrap();
    assert!(marker("whole").starts_with("harness group\n"));
    assert!(marker("whole/plate_0deg").starts_with("harness case\n"));
    assert_eq!(
        files_in(&d.join("whole")),
        [
            "cp_vs_angle.csv",
            "cp_vs_angle.svg",
            "plate_0deg",
            "plate_2deg",
            "plate_4deg",
            "summary.json"
        ]
    );
    assert_eq!(files_in(&d.join("s1")), ["plate_2deg", "plate_4deg"]);
    assert_eq!(files_in(&d.join("s2")), ["plate_0deg"]);
    for (so, s) in [(&s1_out, "1/2"), (&s2_out, "2/2")] {
        assert!(
            !so.contains("plate sweep: Cp"),
            "a shard prints no table: {so}"
        );
        assert!(so.contains(&format!("shard {s}: no sweep table")), "{so}");
    }
    for case in ["whole/plate_0deg", "s2/plate_0deg", "s1/plate_4deg"] {
        assert!(d.join(case).join("sweep_row.json").is_file(), "{case}");
    }
    let row = json(&d.join("s1/plate_4deg/sweep_row.json"));
    assert_eq!(row["shard"], serde_json::json!({"index": 1, "count": 2}));
    assert_eq!(
        row["sweep"]["angles_deg"],
        serde_json::json!([4.0, 0.0, 2.0])
    );

    // Collected into the default out/collect: the same table.
    let coll_out = ok(d, &["collect", "s1", "s2"]);
    let coll = d.join("out/collect");
    assert_eq!(files_in(&coll), TABLE);
    assert_eq!(
        files_in(&d.join("out")),
        ["collect"],
        "nothing else written"
    );
    for f in ["cp_vs_angle.csv", "cp_vs_angle.svg"] {
        assert!(
            std::fs::read(d.join("whole").join(f)).unwrap() == std::fs::read(coll.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let csv = std::fs::read_to_string(coll.join("cp_vs_angle.csv")).unwrap();
    assert_eq!(csv_cells(&csv, 0), ["0", "2", "4"], "rows sorted by angle");
    // The plate has reached the water: a real table, not zeros.
    let cp_max: Vec<f64> = csv_cells(&csv, csv_column(&csv, "cp_max"))
        .iter()
        .map(|c| c.parse().unwrap())
        .collect();
    assert!(cp_max.iter().all(|c| *c > 1.0), "{csv}");
    // summary.json: equal but for the output paths and the wall times,
    // which are those each case recorded.
    let (whole_sum, _) = summary_parts(&d.join("whole/summary.json"));
    let (coll_sum, walls) = summary_parts(&coll.join("summary.json"));
    assert_eq!(coll_sum, whole_sum);
    for (case, w) in walls {
        let shard = if case == "plate_0deg" { "s2" } else { "s1" };
        let row = json(&d.join(shard).join(&case).join("sweep_row.json"));
        let recorded = row["wall_seconds"].as_f64().unwrap();
        assert!(
            (w - recorded).abs() <= 1e-9 * recorded,
            "{case}: {w} {recorded}"
        );
    }
    let outputs = &json(&coll.join("summary.json"))["outputs"];
    assert_eq!(outputs["cp_vs_angle_csv"], "out/collect/cp_vs_angle.csv");
    // The printed table too.
    assert_eq!(table_block(&coll_out), table_block(&whole_out));
    assert!(
        coll_out.contains("collected 3 case(s) from s1, s2"),
        "{coll_out}"
    );

    // A shard run into a folder with a table removes the table (it no
    // longer describes the cases); collecting that folder gives it back.
    let again = ok(d, &with(&["--shard", "2/2", "--out", "whole"]));
    assert!(again.contains("removed whole/cp_vs_angle.csv"), "{again}");
    assert_eq!(
        files_in(&d.join("whole")),
        ["plate_0deg", "plate_2deg", "plate_4deg"]
    );
    ok(d, &["collect", "whole", "--out", "again"]);
    assert!(
        std::fs::read(d.join("again/cp_vs_angle.csv")).unwrap()
            == std::fs::read(coll.join("cp_vs_angle.csv")).unwrap()
    );
    assert!(
        !tree(d)
            .iter()
            .any(|f| f.ends_with(".partial") || f.ends_with(".tmp")),
        "{:?}",
        tree(d)
    );
}

#[test]
fn bad_shards_are_input_errors_and_an_empty_shard_runs_nothing() {
    let dir = Scratch::new("bad-shard");
    let d = dir.path();
    for (k, why) in [
        ("0/2", "K must be from 1 to N = 2"),
        ("3/2", "K must be from 1 to N = 2"),
        ("1/0", "N (the number of shards) must be at least 1"),
        ("abc", "is not K/N"),
    ] {
        input_error(
            d,
            &["sweep", "plate", "--angles", "0,2", "--shard", k],
            &["--shard", why],
        );
    }
    // Three shards of two angles: the third gets none, runs nothing,
    // writes nothing and succeeds.
    let so = ok(
        d,
        &[
            "sweep", "plate", "--angles", "0,2", "--shard", "3/3", "--out", "s3",
        ],
    );
    assert!(
        so.contains("shard 3/3 of a sweep of 2 angle(s): no angle falls to this shard"),
        "{so}"
    );
    assert!(tree(d).is_empty(), "{:?}", tree(d));
}

#[test]
fn collect_refuses_bad_folders_and_writes_nothing() {
    let dir = Scratch::new("collect-bad");
    let d = dir.path();
    near_plate_cases(d);
    ok(
        d,
        &words("sweep plate --angles 0,2 --end-time 0.0005 --quiet --out a"),
    );
    // A whole sweep's folder collects to its own table.
    ok(d, &["collect", "a", "--out", "a_table"]);
    for f in TABLE {
        if f != "summary.json" {
            assert!(
                std::fs::read(d.join("a").join(f)).unwrap()
                    == std::fs::read(d.join("a_table").join(f)).unwrap(),
                "{f}"
            );
        }
    }
    let row = |angle: &str| d.join("a").join(format!("plate_{angle}deg/sweep_row.json"));
    let put = |folder: &str, text: &str| {
        let p = d.join(folder).join("sweep_row.json");
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    let row0 = std::fs::read_to_string(row("0")).unwrap();
    let row2 = std::fs::read_to_string(row("2")).unwrap();
    put("dup/plate_0deg", &row0);
    put("half/plate_0deg", &row0);
    put(
        "later/plate_2deg",
        &row2.replace("\"end_time_s\": 0.0005", "\"end_time_s\": 0.001"),
    );
    put("bad/plate_0deg", &row0[..row0.len() / 2]);
    std::fs::create_dir_all(d.join("norow/plate_0deg")).unwrap();
    std::fs::create_dir_all(d.join("empty")).unwrap();
    let before = tree(d);
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["collect", "a", "dup"],
            vec![
                "angle 0 deg is given twice",
                "a/plate_0deg/sweep_row.json",
                "dup/plate_0deg/sweep_row.json",
            ],
        ),
        (
            vec!["collect", "a", "missing"],
            vec!["missing: no such directory"],
        ),
        (
            vec!["collect", "empty"],
            vec!["empty: holds no case folder"],
        ),
        (
            vec!["collect", "bad"],
            vec!["bad/plate_0deg/sweep_row.json: malformed row file", "EOF"],
        ),
        (
            vec!["collect", "norow"],
            vec!["norow/plate_0deg/sweep_row.json: missing"],
        ),
        (
            vec!["collect", "half"],
            vec![
                "angle 2 deg of the sweep of half/plate_0deg/sweep_row.json (2 angles) is in none of the folders",
            ],
        ),
        (
            vec!["collect", "half", "later"],
            vec![
                "later/plate_2deg/sweep_row.json: not from the same sweep setup as half/plate_0deg/sweep_row.json",
                "the end time differs (0.001 s against 0.0005 s)",
            ],
        ),
        (
            vec!["collect", "a", "--out", "a"],
            vec!["--out a: overlaps the input folder a"],
        ),
        (
            vec!["collect", "a/plate_0deg", "--out", "x"],
            vec!["a/plate_0deg: is a case folder"],
        ),
    ];
    for (args, wants) in &cases {
        input_error(d, args, wants);
        assert_eq!(tree(d), before, "{args:?} wrote or removed something");
    }
}
