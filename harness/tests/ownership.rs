//! Issue 24, points 1-3 and 13: the harness never deletes or writes into a
//! folder it did not make, never mixes two runs in one result, and refuses
//! result paths it cannot put in place before anything runs.

mod common;

use common::{
    copy_cases, harness, harness_err, harness_ok, one_line_error, stderr, stdout, tree, words,
    Scratch,
};
use std::path::Path;

const SHORT: [&str; 4] = ["--end-time", "0.002", "--output-interval", "0.001"];

fn plate(out: &str) -> Vec<String> {
    let mut v: Vec<String> = ["plate", "2"].iter().map(|s| s.to_string()).collect();
    v.extend(SHORT.iter().map(|s| s.to_string()));
    v.push("--out".into());
    v.push(out.into());
    v
}

fn refused(dir: &Path, args: &[String], expect: &[&str]) {
    let before = tree(dir);
    let t0 = std::time::Instant::now();
    let out = one_line_error(dir, args, 2, expect);
    assert_eq!(stdout(&out), "", "{args:?}");
    assert_eq!(
        tree(dir),
        before,
        "{args:?}: something was written or removed"
    );
    // Refused before the run: no simulation time spent.
    assert!(t0.elapsed().as_secs_f64() < 10.0, "{args:?}: refused late");
}

/// Point 1: a folder with the user's files is never written into or removed.
#[test]
fn a_folder_of_other_files_is_refused() {
    let d = Scratch::new("own-foreign");
    std::fs::create_dir(d.path().join("d")).unwrap();
    std::fs::write(d.path().join("d/thesis.tex"), b"x").unwrap();
    refused(
        d.path(),
        &plate("d"),
        &["output directory d", "was not written by the harness"],
    );
    assert_eq!(std::fs::read(d.path().join("d/thesis.tex")).unwrap(), b"x");
    // The working folder itself.
    std::fs::write(d.path().join("notes.txt"), b"n").unwrap();
    let cwd = d.path().to_str().unwrap().to_string();
    refused(d.path(), &plate(&cwd), &["output directory"]);
    // The case files' folder.
    copy_cases(&d.path().join("C"));
    let mut a = vec!["--cases".to_string(), "C".to_string()];
    a.extend(plate("C"));
    refused(
        d.path(),
        &a,
        &["output directory C", "was not written by the harness"],
    );
    assert!(d.path().join("C/plate.toml").is_file());
    // A staging folder of that name that the harness did not make.
    std::fs::create_dir(d.path().join("r.partial")).unwrap();
    std::fs::write(d.path().join("r.partial/keep"), b"k").unwrap();
    refused(d.path(), &plate("r"), &["staging folder", "r.partial"]);
    assert!(d.path().join("r.partial/keep").is_file());
}

/// Points 1 and 2: a result the harness wrote is replaced by a rerun, and a
/// sibling `NAME.old` of the user's is left alone; nothing is left behind
/// (no lock, no staging folder, no old result).
#[test]
fn a_rerun_replaces_only_its_own_result() {
    let d = Scratch::new("own-rerun");
    std::fs::create_dir(d.path().join("bk.old")).unwrap();
    std::fs::write(d.path().join("bk.old/IMPORTANT"), b"b").unwrap();
    harness_ok(d.path(), &plate("bk"));
    assert!(d.path().join("bk/.harness-result").is_file());
    harness_ok(d.path(), &plate("bk"));
    assert_eq!(
        std::fs::read(d.path().join("bk.old/IMPORTANT")).unwrap(),
        b"b"
    );
    let mut names: Vec<String> = std::fs::read_dir(d.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["bk", "bk.old"], "left behind: {names:?}");
    // A result of another kind is not replaced: collect into a sweep's folder.
    let sweep = "sweep plate --angles 2 --end-time 0.002 --out";
    harness_ok(d.path(), &words(&format!("{sweep} sw")));
    let before = tree(&d.path().join("sw"));
    let err = harness_err(d.path(), &words("collect sw --out bk"), 2);
    assert!(err.contains("another kind (case, not collect)"), "{err}");
    harness_err(d.path(), &words(&format!("{sweep} bk")), 2);
    assert_eq!(tree(&d.path().join("sw")), before);
}

/// Point 13: paths that cannot be renamed into place are refused at the start.
#[test]
fn unrenameable_paths_are_refused_at_once() {
    let d = Scratch::new("own-paths");
    std::fs::create_dir(d.path().join("dir")).unwrap();
    for p in [".", "/", "dir/..", "..", "/dev"] {
        refused(d.path(), &plate(p), &["output directory"]);
    }
}

/// Point 3: two runs on one result name. The second is refused while the
/// first holds the lock, and the first completes whole; a stale lock (its
/// process gone) is taken over.
#[test]
fn two_runs_never_share_a_result() {
    let d = Scratch::new("own-lock");
    let mut child = common::spawn_plate(d.path(), "2", "0.02", "R");
    let t0 = std::time::Instant::now();
    while !d.path().join("R.lock").exists() {
        assert!(t0.elapsed().as_secs() < 60, "no lock taken");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let err = harness_err(d.path(), &words("plate 4 --end-time 0.002 --out R"), 2);
    assert!(err.contains("another harness run (process"), "{err}");
    let st = child.wait().unwrap();
    assert!(st.success());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("R/summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["angle_deg"], 2.0);
    // The result is the first run's: its run id starts with its process id.
    let id = s["run"]["run_id"].as_str().unwrap();
    assert!(id.starts_with(&format!("{}-", child.id())), "{id}");
    assert!(!d.path().join("R.lock").exists(), "the lock is released");
    // A stale lock: a process id that is not running.
    std::fs::write(d.path().join("S.lock"), b"4000000000\n").unwrap();
    harness_ok(d.path(), &plate("S"));
    assert!(!d.path().join("S.lock").exists());
}

/// Every file, folder and link below `root` with its content (files) or
/// target (links), for comparing before and after a run.
fn snapshot(root: &Path) -> std::collections::BTreeMap<String, String> {
    let mut m = std::collections::BTreeMap::new();
    fn walk(root: &Path, p: &Path, m: &mut std::collections::BTreeMap<String, String>) {
        for e in std::fs::read_dir(p).unwrap().flatten() {
            let path = e.path();
            let rel = path.strip_prefix(root).unwrap().display().to_string();
            let ft = std::fs::symlink_metadata(&path).unwrap().file_type();
            if ft.is_symlink() {
                m.insert(
                    rel,
                    format!("link -> {}", std::fs::read_link(&path).unwrap().display()),
                );
            } else if ft.is_dir() {
                m.insert(rel, "dir".into());
                walk(root, &path, m);
            } else {
                m.insert(rel, format!("file {:?}", std::fs::read(&path).unwrap()));
            }
        }
    }
    walk(root, root, &mut m);
    m
}

/// Point 2 of the acceptance: for random folder contents (files, folders,
/// links to files and folders, dangling links) and a random `--out` among
/// them (or new, or nested below them), a run never deletes or changes
/// anything it did not write: every entry that was there is there after,
/// the same. (Seeded: the same cases every run.)
#[test]
fn a_run_never_touches_what_it_did_not_write() {
    let mut rng = common::Rng(0x2400_5eed_0bad_cafe);
    let d = Scratch::new("own-prop");
    for case in 0..24 {
        let root = d.path().join(format!("c{case}"));
        std::fs::create_dir(&root).unwrap();
        let mut names: Vec<String> = Vec::new();
        for k in 0..(2 + rng.next_u64() % 5) {
            let name = format!("e{k}");
            let p = root.join(&name);
            match rng.next_u64() % 5 {
                0 | 1 => std::fs::write(&p, format!("user data {k}")).unwrap(),
                2 => {
                    std::fs::create_dir(&p).unwrap();
                    if rng.next_u64() % 2 == 0 {
                        std::fs::write(p.join("inner.txt"), b"inner").unwrap();
                    }
                }
                3 => {
                    let target = names.last().cloned().unwrap_or_else(|| "nowhere".into());
                    std::os::unix::fs::symlink(&target, &p).unwrap();
                }
                _ => {
                    std::fs::create_dir(&p).unwrap();
                    std::fs::create_dir(p.join("sub")).unwrap();
                    std::fs::write(p.join("sub/deep.txt"), b"deep").unwrap();
                }
            }
            names.push(name);
        }
        let before = snapshot(&root);
        let pick = names[(rng.next_u64() % names.len() as u64) as usize].clone();
        let out = match rng.next_u64() % 5 {
            0 => "fresh".to_string(),
            1 => format!("{pick}/nested"),
            2 => format!("{pick}/.."),
            _ => pick.clone(),
        };
        let o = harness(
            &root,
            &[
                "plate",
                "2",
                "--end-time",
                "0.0005",
                "--output-interval",
                "0.001",
                "--out",
                &out,
            ],
        );
        let after = snapshot(&root);
        for (k, v) in &before {
            assert_eq!(
                after.get(k),
                Some(v),
                "case {case}: --out {out} changed or removed {k} (exit {:?}: {})",
                o.status.code(),
                stderr(&o)
            );
        }
        // A refusal writes nothing at all; a success adds only its result.
        match o.status.code() {
            Some(2) => assert_eq!(after, before, "case {case}: --out {out}: refused but wrote"),
            Some(0) => {
                for k in after.keys().filter(|k| !before.contains_key(*k)) {
                    let top = out.split('/').next().unwrap();
                    assert!(
                        k.starts_with(top) && !k.ends_with(".lock") && !k.contains(".partial"),
                        "case {case}: --out {out} left {k}"
                    );
                }
            }
            c => panic!("case {case}: --out {out}: exit {c:?}: {}", stderr(&o)),
        }
    }
}

/// Point 1 (collect) and 14 (a linked result folder): collect never
/// replaces a sweep's folder, and a result path that is a symbolic link is
/// refused (it was replaced by a real folder).
#[test]
fn collect_and_links_are_refused() {
    let d = Scratch::new("own-collect");
    let sweep = |out: &str| common::short_sweep(d.path(), out);
    sweep("shA");
    sweep("fullA");
    let before = tree(&d.path().join("fullA"));
    let err = harness_err(d.path(), &words("collect shA --out fullA"), 2);
    assert!(err.contains("another kind (group, not collect)"), "{err}");
    assert_eq!(tree(&d.path().join("fullA")), before);
    std::os::unix::fs::symlink("shA/plate_2deg", d.path().join("link")).unwrap();
    refused(d.path(), &plate("link"), &["is a symbolic link"]);
}

/// Acceptance point 3: two runs on one name started 0.1-1 s apart never
/// leave a mixed folder: the later is refused while the other runs (or,
/// once it has finished, replaces its result whole); the result's files
/// agree with one summary (its run id, a run that succeeded; its steps in
/// gauges.csv, its snapshots on disk).
#[test]
fn runs_started_apart_never_mix() {
    for delay in [0.1, 0.3, 1.0] {
        let d = Scratch::new("own-apart");
        let spawn = |angle: &str| common::spawn_plate(d.path(), angle, "0.01", "R");
        let mut a = spawn("2");
        std::thread::sleep(std::time::Duration::from_secs_f64(delay));
        let mut b = spawn("4");
        let (sa, sb) = (a.wait().unwrap(), b.wait().unwrap());
        // Each run succeeds or is refused (exit 2), and one succeeds. Which
        // one takes the name first is the machine's business: on a loaded
        // machine the second may start its work before the first.
        for (st, who) in [(sa, "first"), (sb, "second")] {
            assert!(
                st.success() || st.code() == Some(2),
                "{delay} s: the {who} run: {st:?}"
            );
        }
        assert!(
            sa.success() || sb.success(),
            "{delay} s: both runs were refused"
        );
        let winners: Vec<u32> = [(sa, a.id()), (sb, b.id())]
            .into_iter()
            .filter(|(st, _)| st.success())
            .map(|(_, id)| id)
            .collect();
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(d.path().join("R/summary.json")).unwrap(),
        )
        .unwrap();
        let id = s["run"]["run_id"].as_str().unwrap();
        assert!(
            winners.iter().any(|w| id.starts_with(&format!("{w}-"))),
            "{delay} s: {id} is not the run id of a run that succeeded ({winners:?})"
        );
        let steps = s["run"]["steps"].as_u64().unwrap() as usize;
        let csv = std::fs::read_to_string(d.path().join("R/gauges.csv")).unwrap();
        assert_eq!(
            csv.lines().count(),
            steps + 3,
            "{delay} s: gauges.csv is not the summary's run"
        );
        assert_eq!(
            csv.lines().next().unwrap(),
            format!("# harness run {id}"),
            "{delay} s"
        );
        let vtus = std::fs::read_dir(d.path().join("R/vtk")).unwrap().count();
        assert_eq!(
            vtus as u64,
            s["outputs"]["vtk_snapshots"].as_u64().unwrap(),
            "{delay} s"
        );
        assert!(!d.path().join("R.lock").exists() && !d.path().join("R.partial").exists());
    }
}
