//! Bad input: each case gives a one-line error naming the file, the field
//! and the reason, exit code 2, and no output files.

mod common;

use common::{
    copy_cases, dev_full, edit_case, one_line_error, replace_lines, run_in_scratch, stderr, stdout,
    tree, words, Scratch,
};
use std::path::Path;

/// Runs the binary in a fresh folder and checks the failure contract:
/// exit code 2, one line on standard error starting with `harness: error:`
/// and containing every `expect`ed piece, nothing on standard output, and
/// no file or folder created.
fn fails(setup: impl FnOnce(&Path), args: &[&str], expect: &[&str]) {
    let dir = Scratch::new("bad");
    setup(dir.path());
    let before = tree(dir.path());
    let out = one_line_error(dir.path(), args, 2, expect);
    let err = stderr(&out);
    assert!(err.starts_with("harness: error: "), "{args:?}: {err}");
    assert_eq!(
        stdout(&out),
        "",
        "{args:?}: nothing may be printed on stdout"
    );
    assert_eq!(tree(dir.path()), before, "{args:?}: files were created");
}

/// Copies the case files into `<dir>/cases` with `edit` applied to `file`.
fn edited(file: &'static str, edit: impl Fn(&str) -> String) -> impl FnOnce(&Path) {
    move |dir: &Path| {
        let cases = dir.join("cases");
        copy_cases(&cases);
        edit_case(&cases, file, edit);
    }
}

fn replace_line(prefix: &'static str, with: &'static str) -> impl Fn(&str) -> String {
    move |t: &str| replace_lines(t, |l| l.starts_with(prefix), with)
}

fn nothing(_: &Path) {}

/// A refused edit: the case file (copied with the others into `cases`),
/// the start of its line to replace, the line put instead, the command line
/// and the pieces of the error.
type Edit = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static [&'static str],
);

/// [`fails`] for each edit of `edits`.
fn edits_fail(edits: &[Edit]) {
    for &(file, prefix, with, args, expect) in edits {
        fails(
            edited(file, replace_line(prefix, with)),
            &words(args),
            expect,
        );
    }
}

/// [`fails`] for each `(command line, pieces of the error)` of `runs`, in
/// an empty folder.
fn args_fail(runs: &[(&str, &[&str])]) {
    for &(args, expect) in runs {
        fails(nothing, &words(args), expect);
    }
}

#[test]
fn unknown_subcommand() {
    fails(
        nothing,
        &["frobnicate"],
        &["unrecognized subcommand", "frobnicate"],
    );
}

#[test]
#[rustfmt::skip]
fn unknown_case() {
    args_fail(&[
        ("run nosuch.toml", &["nosuch.toml", "cannot read"]),
        ("sweep block", &["block", "possible values: plate"]),
    ]);
    edits_fail(&[
        ("plate.toml", "kind = ", "kind = \"boat\"", "run cases/plate.toml", &["plate.toml:", "case.kind", "unknown case `boat`"]),
    ]);
}

#[test]
#[rustfmt::skip]
fn malformed_toml() {
    edits_fail(&[
        ("plate.toml", "[tank]", "[tank", "--cases cases plate 2deg", &["plate.toml:", "malformed TOML"]),
        ("block.toml", "beta = ", "beta = 0.97 0.98", "--cases cases block 500", &["block.toml:", "malformed TOML"]),
    ]);
}

#[test]
#[rustfmt::skip]
fn missing_parameter() {
    // A key of the case's own tables is required (a key of the solver's
    // tables takes the core's default: tests/casefile.rs).
    edits_fail(&[
        ("plate.toml", "velocity_m_s = ", "", "--cases cases plate 2deg", &["plate.toml:", "plate.velocity_m_s", "missing field"]),
        ("block.toml", "gap_m = ", "", "--cases cases block all", &["block.toml:", "block.gap_m", "missing field"]),
        ("plate.toml", "gauges_m = ", "", "--cases cases plate 2", &["plate.toml:", "plate.gauges_m", "missing field"]),
    ]);
}

#[test]
#[rustfmt::skip]
fn wrong_type_or_unknown_key() {
    edits_fail(&[
        ("plate.toml", "courant = ", "courant = \"fast\"", "--cases cases plate 2", &["plate.toml:", "time.courant", "invalid type"]),
        ("plate.toml", "courant = ", "courant = 0.2\ncourrant = 0.3", "--cases cases plate 2", &["plate.toml:", "time.courrant", "unknown field"]),
        // A misspelt variant of the source, and a table of the old layout.
        ("plate.toml", "source = ", "source = { divergance = { relaxation = 0.05 } }", "--cases cases plate 2", &["plate.toml:", "pressure.source", "unknown variant `divergance`"]),
        ("plate.toml", "[kernel]", "[numerics]\nbeta = 0.97\n[kernel]", "--cases cases plate 2", &["plate.toml:", "numerics: unknown table", "[kernel]"]),
        // A sensor the gauges do not have.
        ("plate.toml", "sensor = ", "sensor = \"force\"", "--cases cases plate 2", &["plate.toml:", "plate.sensor", "unknown variant `force`"]),
    ]);
}

#[test]
#[rustfmt::skip]
fn negative_parameter() {
    // Checked by the core's Config::validate, named by its TOML key.
    edits_fail(&[
        ("plate.toml", "l0_m = ", "l0_m = -0.001", "--cases cases plate 2deg", &["plate.toml:", "kernel.l0_m", "must be > 0"]),
        ("block.toml", "dt_max_s = ", "dt_max_s = -1e-3", "--cases cases block 500", &["block.toml:", "time.dt_max_s", "must be > 0"]),
        // Checked by the core's builder.
        ("plate.toml", "velocity_m_s = ", "velocity_m_s = -0.786", "--cases cases plate 2deg", &["plate.toml:", "plate.velocity_m_s", "must be > 0"]),
        ("block.toml", "gap_m = ", "gap_m = -0.1", "--cases cases block 1000", &["block.toml:", "block.gap_m", "must be >= 0"]),
        ("block.toml", "densities_kg_m3 = ", "densities_kg_m3 = [500.0, -1000.0]", "--cases cases block all", &["block.toml:", "block.densities_kg_m3", "must be > 0"]),
        ("plate.toml", "wall_layers = ", "wall_layers = -1", "--cases cases plate 2", &["plate.toml:", "tank.wall_layers", "invalid value"]),
        ("plate.toml", "end_time_s = ", "end_time_s = -0.15", "--cases cases plate 2", &["plate.toml:", "output.end_time_s", "must be finite and > 0"]),
    ]);
    args_fail(&[
        ("block -500", &["density", "must be > 0"]),
        ("plate 2 --end-time -1", &["--end-time", "> 0"]),
    ]);
}

#[test]
#[rustfmt::skip]
fn angle_outside_0_to_45_degrees() {
    args_fail(&[
        ("plate 50deg", &["50deg", "outside 0 to 45 degrees"]),
        ("plate -2", &["outside 0 to 45 degrees"]),
        ("sweep plate --angles 0,46", &["--angles", "outside 0 to 45 degrees"]),
    ]);
    edits_fail(&[
        ("plate.toml", "angle_deg = ", "angle_deg = 60.0", "run cases/plate.toml", &["plate.toml:", "plate.angle_deg", "[0, 45]"]),
        ("plate.toml", "angles_deg = ", "angles_deg = [0, 5, 90]", "--cases cases sweep plate", &["plate.toml:", "sweep.angles_deg", "outside 0 to 45"]),
    ]);
}

#[test]
fn particle_counts_above_the_compiled_capacity() {
    // The error points at the file's `[fluid]` table.
    let fluid_line = |file: &str| {
        let text =
            std::fs::read_to_string(format!("{}/../cases/{file}", env!("CARGO_MANIFEST_DIR")))
                .unwrap();
        let n = text.lines().position(|l| l.trim() == "[fluid]").unwrap() + 1;
        format!("{file}:{n}:")
    };
    let plate = fluid_line("plate.toml");
    // 116 rows of water, as high as the walls: 9898 + 832 fluid.
    fails(
        edited("plate.toml", replace_line("ny = 100 ", "ny = 108")),
        &["--cases", "cases", "plate", "2"],
        &[
            plate.as_str(),
            "fluid.nx*fluid.ny",
            "12360 particles",
            "compiled capacity 11532",
        ],
    );
    // Deeper water than the triangular pool's walls: named at the walls.
    fails(
        edited("plate.toml", replace_line("ny = 100 ", "ny = 120")),
        &["--cases", "cases", "plate", "2"],
        &[
            "plate.toml:",
            "tank.side_height_l0",
            "116 rows",
            "lower than the water's 129 rows",
        ],
    );
    let block = fluid_line("block.toml");
    fails(
        edited("block.toml", replace_line("nx = 10 ", "nx = 20")),
        &["--cases", "cases", "block", "500"],
        &[
            block.as_str(),
            "block.nx*block.ny",
            "3408 particles",
            "compiled capacity 3308",
        ],
    );
}

#[test]
fn output_directory_that_cannot_be_written() {
    // A path below a regular file cannot be created, even by root.
    fails(
        |d: &Path| std::fs::write(d.join("a-file"), b"x").unwrap(),
        &[
            "plate",
            "2deg",
            "--end-time",
            "0.001",
            "--out",
            "a-file/out",
        ],
        &["output directory", "a-file/out", "cannot create"],
    );
    fails(
        |d: &Path| std::fs::write(d.join("a-file"), b"x").unwrap(),
        &["block", "all", "--end-time", "0.001", "--out", "a-file"],
        &["output directory", "a-file", "cannot create"],
    );
}

/// Copies the wedge's case file into `<dir>/cases` with `edit` applied.
fn wedge_edited(edit: impl Fn(&str) -> String) -> impl FnOnce(&Path) {
    move |dir: &Path| {
        let cases = dir.join("cases");
        std::fs::create_dir_all(&cases).unwrap();
        let text = std::fs::read_to_string(common::cases_dir().join("wedge.toml")).unwrap();
        let new = edit(&text);
        std::fs::write(cases.join("wedge.toml"), new).unwrap();
    }
}

/// Bad wedge input: a deadrise outside (0, 90) on the command line or in
/// the file, a wedge wider than the tank, a bad analysis fraction: one
/// line, exit 2, nothing written (the case is built before any output).
#[test]
fn bad_wedge_input() {
    let same = |t: &str| t.to_string();
    for a in ["95deg", "90", "0", "-5"] {
        fails(
            wedge_edited(same),
            &["--cases", "cases", "wedge", a],
            &[
                "deadrise (command line)",
                "must be in (0, 90) degrees",
                "wedge.toml",
            ],
        );
    }
    fails(
        wedge_edited(same),
        &["--cases", "cases", "wedge", "steep"],
        &["`steep` is not an angle"],
    );
    // The file's own errors: the start of a line, the line put instead, the
    // command line and the pieces of the error.
    #[rustfmt::skip]
    let edits: [(&'static str, &'static str, &str, &[&str]); 4] = [
        ("deadrise_deg = ", "deadrise_deg = 120.0", "--cases cases run cases/wedge.toml", &["wedge.toml:", "wedge.deadrise_deg", "must be in (0, 90) degrees"]),
        ("half_width_m = ", "half_width_m = 0.1", "--cases cases wedge 30deg", &["wedge.toml:", "wedge.half_width_m", "the wedge is wider than the tank"]),
        ("end_wetted_fraction = ", "end_wetted_fraction = 1.5", "--cases cases wedge 30", &["wedge.toml:", "analysis.end_wetted_fraction", "must be in (0, 1]"]),
        ("velocity_m_s = ", "velocity_m_s = 0.0", "--cases cases wedge 30", &["wedge.toml:", "wedge.velocity_m_s", "must be > 0"]),
    ];
    for (prefix, with, args, expect) in edits {
        fails(
            wedge_edited(replace_line(prefix, with)),
            &words(args),
            expect,
        );
    }
}

/// Issue 24, point 11: a global option the command does not use is refused,
/// not ignored.
#[test]
#[rustfmt::skip]
fn unused_options_are_refused() {
    args_fail(&[
        ("bench block --runs 1 --end-time 0.002", &["--end-time is not used by `harness bench`"]),
        ("bench --out x", &["--out is not used by `harness bench`"]),
        ("list --jobs 2", &["--jobs is not used by `harness list`"]),
        ("validate --output-interval 0.01", &["--output-interval is not used by `harness validate`"]),
        ("collect a --end-time 1", &["--end-time is not used by `harness collect`"]),
    ]);
}

/// Issue 24, point 12: the capacity error of a gauge's face names its key
/// and the largest face allowed.
#[test]
fn a_face_too_wide_names_its_key() {
    fails(
        edited(
            "plate.toml",
            replace_line("sensor_face_m = ", "sensor_face_m = 0.025"),
        ),
        &["--cases", "cases", "plate", "2"],
        &["plate.toml:", "plate.sensor_face_m", "at most 23 l0"],
    );
}

/// Issue 24, point 8: results that cannot be written to standard output
/// (a full device) are not a success: exit 2, one line on standard error.
#[test]
fn a_full_standard_output_is_an_error() {
    let dir = Scratch::new("devfull");
    let full = dev_full();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["--cases", common::cases_dir().to_str().unwrap(), "list"])
        .current_dir(dir.path())
        .stdout(full)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("cannot write the results to standard output"),
        "{err}"
    );
}

/// Issue 24, point 14: a transducer too slow to read an impact, and an
/// empty cases folder, are said plainly.
#[test]
fn small_ones_are_said() {
    fails(
        edited(
            "plate.toml",
            replace_line("sensor_time_constant_s = ", "sensor_time_constant_s = 1e9"),
        ),
        &["--cases", "cases", "plate", "2"],
        &[
            "plate.toml:",
            "plate.sensor_time_constant_s",
            "at most 0.1 s",
        ],
    );
    fails(
        |d: &Path| std::fs::create_dir(d.join("empty")).unwrap(),
        &["--cases", "empty", "list"],
        &["no case files (*.toml)"],
    );
}

/// Issue 24, point 7: collect refuses rows no run writes (a zero dynamic
/// pressure, a negative reference), naming the file and the field.
#[test]
fn collect_refuses_impossible_rows() {
    for (from, to, field) in [
        (
            "\"dynamic_pressure_pa\": ",
            "\"dynamic_pressure_pa\": 0.0, \"x\": ",
            "dynamic_pressure_pa",
        ),
        (
            "\"reference_cp\": ",
            "\"reference_cp\": -5.0, \"x\": ",
            "reference_cp",
        ),
    ] {
        let setup = move |d: &Path| {
            common::short_sweep(d, "s");
            let p = d.join("s/plate_2deg/sweep_row.json");
            let t = std::fs::read_to_string(&p).unwrap();
            // Replace the value: drop the old one after the inserted field.
            let a = t.find(from).unwrap();
            let b = a + t[a..].find([',', '\n']).unwrap();
            let new = format!("{}{}{}", &t[..a], to.trim_end_matches(", \"x\": "), &t[b..]);
            std::fs::write(&p, new).unwrap();
        };
        fails(
            setup,
            &["collect", "s", "--out", "c"],
            &["sweep_row.json", field],
        );
    }
}

/// Issue 24, point 14: a huge density names its case in exponent form,
/// and the transducer's time constant prints as the case file wrote it.
#[test]
fn names_and_numbers_print_short() {
    let (d, so) = run_in_scratch("short-names", "block 1e30 --end-time 0.0001 --out b");
    assert!(so.contains("block_1e30"), "{so}");
    let so = common::harness_ok(
        d.path(),
        &["plate", "2", "--end-time", "0.0005", "--out", "p"],
    );
    assert!(so.contains("time constant 0.100 ms"), "{so}");
}
