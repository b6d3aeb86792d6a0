//! Issue 24, point 9: no input makes the harness hang. A case file that is
//! a link to /dev/zero or a FIFO is refused by `list` at once; a snapshot of
//! a run folder that is a FIFO is refused by `view`; the projection blend
//! at its end of range, 1.0 (the Laplacian alone), which blows up in still
//! water, stops with one line instead of stepping ever smaller.

mod common;

use common::{harness, replace_lines, run_in_scratch, stderr, stdout, words, Scratch};
use std::time::Instant;

fn mkfifo(p: &std::path::Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn list_refuses_devices_and_fifos() {
    let d = Scratch::new("hang-list");
    let cases = d.path().join("cases");
    common::copy_cases(&cases);
    std::os::unix::fs::symlink("/dev/zero", cases.join("x.toml")).unwrap();
    mkfifo(&cases.join("f.toml"));
    let t0 = Instant::now();
    let o = harness(d.path(), &["--cases", "cases", "list"]);
    assert!(t0.elapsed().as_secs() < 20, "list took {:?}", t0.elapsed());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let so = stdout(&o);
    for n in ["x.toml", "f.toml"] {
        assert!(
            so.lines()
                .any(|l| l.contains(n) && l.contains("not a regular file")),
            "{so}"
        );
    }
    assert!(so.contains("plate    plate"), "{so}");
}

#[test]
fn view_refuses_a_fifo_snapshot() {
    let (d, _) = run_in_scratch(
        "hang-view",
        "plate 2 --end-time 0.001 --output-interval 0.0005 --out r",
    );
    let vtu = d.path().join("r/vtk/particles_00001.vtu");
    std::fs::remove_file(&vtu).unwrap();
    mkfifo(&vtu);
    let t0 = Instant::now();
    let o = harness(d.path(), &["view", "r"]);
    assert!(t0.elapsed().as_secs() < 20, "view took {:?}", t0.elapsed());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(!d.path().join("r/view.html").exists());
}

#[test]
fn the_laplacian_alone_stops_with_one_line() {
    let d = Scratch::new("hang-blend");
    let cases = d.path().join("cases");
    common::copy_cases(&cases);
    let p = cases.join("plate.toml");
    let t = std::fs::read_to_string(&p).unwrap();
    let t = replace_lines(
        &t,
        |l| l.starts_with("operator = "),
        "operator = { projection = { blend = 1.0 } }",
    );
    std::fs::write(&p, t).unwrap();
    let t0 = Instant::now();
    let o = harness(
        d.path(),
        &words("--cases cases plate 2 --end-time 0.05 --out r"),
    );
    assert!(t0.elapsed().as_secs() < 60, "took {:?}", t0.elapsed());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    let errs: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("harness: error:"))
        .collect();
    assert_eq!(errs.len(), 1);
    assert!(errs[0].contains("unhealthy run, stopped"), "{}", errs[0]);
}
