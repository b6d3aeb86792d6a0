//! Helpers of the harness tests: scratch folders, running the built binary,
//! listing what a run left behind.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU32, Ordering};

static COUNTER: AtomicU32 = AtomicU32::new(0);

/// A fresh, empty scratch folder (removed when dropped).
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(tag: &str) -> Scratch {
        let n = COUNTER.fetch_add(1, Ordering::SeqCst);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let p = std::env::temp_dir().join(format!(
            "harness-test-{tag}-{}-{n}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&p).unwrap();
        Scratch(p)
    }
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The repository's `cases/` folder.
pub fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("cases")
}

/// The words of the command line `line`, as arguments for [`harness`] (the
/// tests' arguments hold no spaces).
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// Runs the built `harness` binary with `args` in `cwd`.
pub fn harness<A: AsRef<OsStr>>(cwd: &Path, args: &[A]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("run the harness binary")
}

/// Runs the harness in `cwd`, asserts exit 0 and returns its stdout.
pub fn harness_ok<A: AsRef<OsStr> + Debug>(cwd: &Path, args: &[A]) -> String {
    harness_ok_with_stderr(cwd, args).0
}

/// A fresh scratch folder `tag` and the stdout of a run of the command
/// line `line` (see [`words`]) in it that exits 0.
pub fn run_in_scratch(tag: &str, line: &str) -> (Scratch, String) {
    let dir = Scratch::new(tag);
    let so = harness_ok(dir.path(), &words(line));
    (dir, so)
}

/// Runs the harness in `cwd`, asserts exit 0 and returns its stdout and
/// its stderr.
pub fn harness_ok_with_stderr<A: AsRef<OsStr> + Debug>(cwd: &Path, args: &[A]) -> (String, String) {
    let out = harness(cwd, args);
    let (so, se) = (stdout(&out), stderr(&out));
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}\nstdout: {so}\nstderr: {se}"
    );
    (so, se)
}

/// Runs the harness in `cwd`, asserts exit `code` and returns its stderr.
pub fn harness_err<A: AsRef<OsStr>>(cwd: &Path, args: &[A], code: i32) -> String {
    let out = harness(cwd, args);
    let se = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{se}");
    se
}

/// Runs the harness in `cwd` and asserts that it exits with `code` and one
/// line on stderr holding every piece of `expect`; returns the run's output.
pub fn one_line_error<A: AsRef<OsStr> + Debug>(
    cwd: &Path,
    args: &[A],
    code: i32,
    expect: &[&str],
) -> Output {
    let out = harness(cwd, args);
    let (so, se) = (stdout(&out), stderr(&out));
    assert_eq!(
        out.status.code(),
        Some(code),
        "{args:?}: exit code\nstdout: {so}\nstderr: {se}"
    );
    assert_eq!(se.lines().count(), 1, "{args:?}: one line: {se:?}");
    for e in expect {
        assert!(se.contains(e), "{args:?}: `{e}` missing from: {se}");
    }
    out
}

/// `text` with every line for which `is_target` holds replaced by `with`,
/// its lines joined by `\n` (no newline at the end).
pub fn replace_lines(text: &str, is_target: impl Fn(&str) -> bool, with: &str) -> String {
    text.lines()
        .map(|l| if is_target(l) { with } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Asserts that each of `files` (relative paths) is a file below `dir`.
pub fn assert_files(dir: &Path, files: &[&str]) {
    for f in files {
        assert!(dir.join(f).is_file(), "{f} missing: {:?}", tree(dir));
    }
}

/// `/dev/full` opened for writing: every write to it fails (no space).
pub fn dev_full() -> std::fs::File {
    std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap()
}

/// Every file and folder below `dir`, relative and sorted.
pub fn tree(dir: &Path) -> Vec<String> {
    fn walk(base: &Path, d: &Path, out: &mut Vec<String>) {
        if let Ok(rd) = std::fs::read_dir(d) {
            for e in rd.flatten() {
                let p = e.path();
                out.push(p.strip_prefix(base).unwrap().display().to_string());
                if p.is_dir() {
                    walk(base, &p, out);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Copies the repository's `cases/` (with its reference table) into `dst`.
pub fn copy_cases(dst: &Path) {
    let src = cases_dir();
    std::fs::create_dir_all(dst.join("reference")).unwrap();
    for f in ["plate.toml", "block.toml"] {
        std::fs::copy(src.join(f), dst.join(f)).unwrap();
    }
    for f in ["plate_cp.csv", "plate_table2.csv"] {
        std::fs::copy(src.join("reference").join(f), dst.join("reference").join(f)).unwrap();
    }
}

/// Applies `edit` to the case file `file` of the folder `cases`; the edit
/// must change it.
pub fn edit_case(cases: &Path, file: &str, edit: impl Fn(&str) -> String) {
    let p = cases.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    let new = edit(&text);
    assert_ne!(new, text, "the edit changed nothing");
    std::fs::write(&p, new).unwrap();
}

/// Copies the repository's reference tables into `dst/reference`.
pub fn copy_references(dst: &Path) {
    let src = cases_dir().join("reference");
    std::fs::create_dir_all(dst.join("reference")).unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(e.path(), dst.join("reference").join(e.file_name())).unwrap();
    }
}

/// Copies every case file of the repository's `cases/`, and its reference
/// tables, into `dst`.
pub fn copy_all_cases(dst: &Path) {
    copy_references(dst);
    for e in std::fs::read_dir(cases_dir()).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
        }
    }
}

/// A one-angle plate sweep (2 deg, 1 ms) into `out`, run in `dir`.
#[allow(dead_code)]
pub fn short_sweep(dir: &Path, out: &str) -> String {
    harness_ok(
        dir,
        &[
            "sweep",
            "plate",
            "--angles",
            "2",
            "--end-time",
            "0.001",
            "--out",
            out,
        ],
    )
}

/// Starts `harness plate ANGLE` to `end` (s), snapshots every ms, into
/// `out`, in `dir`, without waiting.
#[allow(dead_code)]
pub fn spawn_plate(dir: &Path, angle: &str, end: &str, out: &str) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_harness"))
        .args([
            "plate",
            angle,
            "--end-time",
            end,
            "--output-interval",
            "0.001",
            "--out",
            out,
        ])
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// xorshift64* pseudo-random numbers (deterministic, seeded).
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0.max(1);
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

/// The index of the column `name` in the header line of the CSV table
/// `csv`.
pub fn csv_column(csv: &str, name: &str) -> usize {
    csv.lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("a {name} column"))
}

/// The cells of the column `col` of the CSV table `csv`, one per line
/// below its header.
pub fn csv_cells(csv: &str, col: usize) -> Vec<&str> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap())
        .collect()
}

/// The shipped case file `$file` (in [`cases_dir`]) loaded as the case kind
/// `$kind` (a variant of `harness::casefile::CaseSpec`); panics if the file
/// holds another kind.
#[allow(unused_macros)]
macro_rules! shipped_case {
    ($file:literal, $kind:path) => {
        match harness::casefile::load(&$crate::common::cases_dir().join($file)).unwrap() {
            $kind(spec) => spec,
            other => panic!("{} is not a {} case: {other:?}", $file, stringify!($kind)),
        }
    };
}
#[allow(unused_imports)]
pub(crate) use shipped_case;
