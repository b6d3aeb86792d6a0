//! Inputs that pass the case-file checks but lead nowhere good end with a
//! clear one-line error and a non-zero exit, never with NaN in the outputs
//! or a run that looks hung; a rerun that fails leaves the earlier result
//! whole (issue 10).

mod common;

use common::{
    copy_all_cases, dev_full, edit_case, harness, harness_ok, harness_ok_with_stderr,
    replace_lines, stderr, stdout, tree, words, Scratch,
};
use std::path::Path;

/// Copies every case file and the reference data into `<dir>/cases`,
/// with `edit` applied to `file`.
fn cases_with(dir: &Path, file: &str, edit: impl Fn(&str) -> String) {
    let dst = dir.join("cases");
    copy_all_cases(&dst);
    edit_case(&dst, file, edit);
}

/// Every file below `d` with its bytes, by relative path.
fn files_of(d: &Path) -> Vec<(String, Vec<u8>)> {
    tree(d)
        .into_iter()
        .filter(|p| d.join(p).is_file())
        .map(|p| {
            let b = std::fs::read(d.join(&p)).unwrap();
            (p, b)
        })
        .collect()
}

/// Replaces the line that starts with `key` by `key = value`.
fn set(key: &'static str, value: &'static str) -> impl Fn(&str) -> String {
    move |t: &str| {
        let is_key = |l: &str| {
            l.trim_start().starts_with(key) && l[key.len()..].trim_start().starts_with('=')
        };
        replace_lines(t, is_key, &format!("{key} = {value}"))
    }
}

/// In a fresh scratch folder `tag` with the cases (`file` rewritten as it
/// is), a run of the command line `args` (into `run`) that succeeds; the
/// folder and the files of `run`.
fn completed_run(tag: &str, file: &str, args: &str) -> (Scratch, Vec<(String, Vec<u8>)>) {
    let dir = Scratch::new(tag);
    cases_with(dir.path(), file, |t| t.to_string() + "\n");
    let out = harness(dir.path(), &words(args));
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let before = files_of(&dir.path().join("run"));
    (dir, before)
}

/// Sets `key = value` in the case file `file` of `<dir>/cases`.
fn set_in(dir: &Path, file: &str, key: &'static str, value: &'static str) {
    edit_case(&dir.join("cases"), file, set(key, value));
}

/// The short 2 deg plate run of the rerun checks: 1 ms, snapshots every
/// 0.5 ms, into `run`.
const SHORT_PLATE: &str = "plate 2deg --end-time 0.001 --output-interval 0.0005 --out run";

/// One line on stderr starting `harness: error:` with every piece of
/// `expect`; the exit code `code`.
fn one_error(out: &std::process::Output, code: i32, expect: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(code), "exit code; stderr: {err}");

    let errors: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("harness: error: "))
        .collect();
    assert_eq!(errors.len(), 1, "one error line, got: {err:?}");
    for e in expect {
        assert!(errors[0].contains(e), "`{e}` missing from: {err}");
    }
}

#[test]
fn upward_gravity_in_the_dam_break_is_bad_input() {
    let dir = Scratch::new("rob-gy");
    cases_with(dir.path(), "dambreak.toml", set("gravity_y_m_s2", "9.81"));
    let before = tree(dir.path());
    let out = harness(dir.path(), &["dambreak", "--end-time", "0.002"]);
    one_error(&out, 2, &["dambreak.toml", "gravity_y_m_s2", "must be < 0"]);
    assert_eq!(tree(dir.path()), before, "files were created");
}

#[test]
fn fluid_thrown_out_of_the_domain_is_a_run_time_error() {
    let dir = Scratch::new("rob-gx");
    cases_with(dir.path(), "dambreak.toml", set("gravity_x_m_s2", "1.0e6"));
    let out = harness(dir.path(), &["dambreak", "--end-time", "0.05"]);
    one_error(&out, 1, &["fluid particles have left the domain", "t = "]);
    assert!(!stdout(&out).contains("NaN"), "{}", stdout(&out));
}

#[test]
fn losing_some_fluid_is_a_warning_and_a_flag() {
    let dir = Scratch::new("rob-lost");
    cases_with(dir.path(), "dambreak.toml", set("gravity_x_m_s2", "1000.0"));
    let (_, err) =
        harness_ok_with_stderr(dir.path(), &words("dambreak --end-time 0.035 --out run"));
    assert!(
        err.contains("harness: warning: dambreak:") && err.contains("have left the domain"),
        "{err}"
    );
    let summary = std::fs::read_to_string(dir.path().join("run").join("summary.json")).unwrap();
    assert!(
        summary.contains("\"fluid_lost_warning\": true"),
        "{summary}"
    );
}

#[test]
fn the_last_step_ends_at_the_end_time() {
    let dir = Scratch::new("rob-dt");
    cases_with(dir.path(), "dambreak.toml", set("dt_max_s", "1.0"));
    harness_ok(dir.path(), &words("dambreak --end-time 0.002 --out run"));
    let csv = std::fs::read_to_string(dir.path().join("run").join("front.csv")).unwrap();
    let last = csv.lines().last().unwrap();
    let t: f64 = last.split(',').next().unwrap().parse().unwrap();
    assert!((t - 0.002).abs() < 1e-8, "last row at t = {t}: {last}");
    assert!(!csv.contains("NaN"), "{csv}");
}

/// An end time just past a step (9.05 ms, the dam break stepping at its
/// 1 ms `dt_max_s` at the start): the last two steps share the 1.05 ms
/// left instead of ending on a 0.05 ms sliver, whose pressure would be
/// about twenty times the step before's (the source is divided by the
/// step).
#[test]
fn the_last_steps_share_the_time_left() {
    let dir = Scratch::new("rob-end");
    harness_ok(dir.path(), &words("dambreak --end-time 0.00905 --out run"));
    let csv = std::fs::read_to_string(dir.path().join("run").join("front.csv")).unwrap();
    let t: Vec<f64> = csv
        .lines()
        .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let n = t.len();
    assert!(
        (t[n - 1] - 0.00905).abs() < 1e-8,
        "last row at t = {}",
        t[n - 1]
    );
    let (last, before, full) = (
        t[n - 1] - t[n - 2],
        t[n - 2] - t[n - 3],
        t[n - 3] - t[n - 4],
    );
    assert!(
        last >= 0.5 * full * (1.0 - 1e-4) && before >= 0.5 * full * (1.0 - 1e-4),
        "last steps {before:e} and {last:e} s after a step of {full:e} s"
    );
}

#[test]
fn a_tiny_dt_max_is_an_error_at_once() {
    let dir = Scratch::new("rob-dtmax");
    cases_with(dir.path(), "dambreak.toml", set("dt_max_s", "1.0e-12"));
    let out = harness(dir.path(), &["dambreak", "--end-time", "0.01"]);
    one_error(&out, 1, &["would take", "steps", "dt_max_s"]);
    // A tiny Courant number: the step shrinks once the water moves.
    let dir = Scratch::new("rob-courant");
    cases_with(dir.path(), "dambreak.toml", set("courant", "1.0e-9"));
    let out = harness(dir.path(), &["dambreak", "--end-time", "0.01"]);
    one_error(&out, 1, &["would take", "steps", "courant"]);
}

#[test]
fn a_step_too_small_to_finish_is_an_error_at_once() {
    let dir = Scratch::new("rob-nu");
    cases_with(dir.path(), "plate.toml", set("viscosity_m2_s", "1.0e6"));
    let t0 = std::time::Instant::now();
    let out = harness(dir.path(), &["plate", "2deg", "--out", "run"]);
    one_error(&out, 1, &["would take", "steps", "viscosity_m2_s"]);
    assert!(t0.elapsed().as_secs() < 60, "took {:?}", t0.elapsed());
    assert!(
        !dir.path().join("run").exists(),
        "a failed run left its folder"
    );
    assert!(
        !dir.path().join("run.partial").exists(),
        "a failed run left its staging folder"
    );
}

/// A rerun that fails at run time leaves the earlier result byte for byte.
#[test]
fn a_failed_rerun_keeps_the_previous_result() {
    let (dir, before) = completed_run("rob-rerun", "plate.toml", SHORT_PLATE);
    assert!(before.iter().any(|(p, _)| p.ends_with("summary.json")));
    // The same case with a viscosity that makes the step hopeless.
    set_in(dir.path(), "plate.toml", "viscosity_m2_s", "1.0e6");
    let out = harness(dir.path(), &words(SHORT_PLATE));
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(
        files_of(&dir.path().join("run")),
        before,
        "the earlier result changed"
    );
    assert!(!dir.path().join("run.partial").exists());
}

/// Interrupted reruns (SIGINT, then SIGKILL) leave the earlier result byte
/// for byte; what they wrote is only in the clearly named `run.partial`,
/// which the next complete run replaces.
#[test]
fn an_interrupted_rerun_keeps_the_previous_result() {
    let (dir, before) = completed_run("rob-int", "plate.toml", SHORT_PLATE);
    let run = dir.path().join("run");
    let partial = dir.path().join("run.partial");
    for signal in ["-INT", "-KILL"] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_harness"))
            .args(words("plate 2deg --output-interval 0.001 --out run"))
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Wait until the rerun has written snapshots of its own.
        let t0 = std::time::Instant::now();
        while !partial.join("vtk").join("particles_00002.vtu").exists() {
            assert!(t0.elapsed().as_secs() < 120, "the rerun wrote no snapshots");
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let ok = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
        let st = child.wait().unwrap();
        assert!(!st.success(), "{signal}: the rerun was not interrupted");
        assert_eq!(
            files_of(&run),
            before,
            "{signal}: the earlier result changed"
        );
    }
    // A complete run replaces both the partial folder and the result.
    let out = harness(dir.path(), &words(SHORT_PLATE));
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!partial.exists(), "the partial folder stayed");
    assert!(run.join("summary.json").exists());
}

/// Every refused file names its line and a reason, including the inputs
/// the parser has no words for.
#[test]
fn messages_name_a_line_and_a_reason() {
    let dir = Scratch::new("rob-msg");
    let cases: [(&str, &[u8], &[&str]); 4] = [
        (
            "ctrl.toml",
            b"#\x01",
            &["ctrl.toml:1:2:", "control character U+0001"],
        ),
        (
            "cr.toml",
            b"[case]\rkind = 1\n",
            &["cr.toml:1:", "malformed TOML:"],
        ),
        (
            "bytes.toml",
            b"[case]\nkind = \"plate\"\n\xff\n",
            &["bytes.toml:3:1:", "not UTF-8"],
        ),
        (
            "nokind.toml",
            b"[numerics]\nl0_m = 1\n",
            &["nokind.toml:1:", "case.kind", "missing"],
        ),
    ];
    for (name, bytes, expect) in cases {
        std::fs::write(dir.path().join(name), bytes).unwrap();
        let out = harness(dir.path(), &["run", name]);
        one_error(&out, 2, expect);
        let line = stderr(&out);
        let reason = line.trim_end().rsplit(": ").next().unwrap_or("");
        assert!(!reason.is_empty(), "{name}: empty reason: {line}");
    }
}

/// Bad input exits 2 even when standard error cannot be written.
#[test]
fn bad_input_exits_2_with_stderr_on_a_full_device() {
    let dir = Scratch::new("rob-full");
    let full = dev_full();
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["plate", "2deg", "--end-time", "-1"])
        .current_dir(dir.path())
        .stderr(full)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(2));
}

/// `-0deg` is the angle 0.
#[test]
fn minus_zero_degrees_is_zero() {
    let dir = Scratch::new("rob-m0");
    let out = harness(
        dir.path(),
        &words("plate -0deg --end-time 0.0005 --output-interval 0.0005"),
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(dir
        .path()
        .join("out")
        .join("plate_0deg")
        .join("summary.json")
        .exists());
    let so = stdout(&out);
    assert!(!so.contains("-0 deg") && !so.contains("plate_-0"), "{so}");
}

/// The dam break (and still water) write through a staging folder too.
#[test]
fn a_failed_dam_break_rerun_keeps_the_previous_result() {
    let args = "dambreak --end-time 0.002 --out run";
    let (dir, before) = completed_run("rob-dbrerun", "dambreak.toml", args);
    let run = dir.path().join("run");
    assert!(before.iter().any(|(p, _)| p == "front.csv"));
    set_in(dir.path(), "dambreak.toml", "gravity_x_m_s2", "1.0e6");
    let out = harness(
        dir.path(),
        &["dambreak", "--end-time", "0.05", "--out", "run"],
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(files_of(&run), before, "the earlier result changed");
    assert!(!dir.path().join("run.partial").exists());
}
