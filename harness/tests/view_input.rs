//! Issue 24, points 6, 10 and 14: `view` refuses what no run writes
//! (non-finite or absurd values, kinds that are not kinds, a NaN time)
//! naming the file and the field; caps the page's size with `--every K`;
//! reads a valid one-line `.pvd`; names `view .` after the folder; removes
//! its own stale temporary page; says what a non-folder DIR is.

mod common;

use common::{harness_ok, one_line_error, tree, words, Scratch};
use std::path::Path;

fn short_run(d: &Path) {
    harness_ok(
        d,
        &words("plate 2 --end-time 0.001 --output-interval 0.00025 --out r"),
    );
}

/// Replaces the first number of the DataArray `name` in snapshot 1.
fn poke(d: &Path, name: &str, value: &str) {
    let p = d.join("r/vtk/particles_00001.vtu");
    let t = std::fs::read_to_string(&p).unwrap();
    let key = format!("Name=\"{name}\"");
    let a = t.find(&key).unwrap();
    let open = a + t[a..].find('>').unwrap() + 1;
    let body = &t[open..];
    let start = open + body.find(|c: char| !c.is_whitespace()).unwrap();
    let end = start + t[start..].find(char::is_whitespace).unwrap();
    let new = format!("{}{value}{}", &t[..start], &t[end..]);
    std::fs::write(&p, new).unwrap();
}

fn refused(d: &Path, args: &[&str], expect: &[&str]) {
    let before = tree(d);
    one_line_error(d, args, 2, expect);
    assert_eq!(tree(d), before, "{args:?}: wrote");
}

#[test]
fn values_no_run_writes_are_refused() {
    for (field, value, expect) in [
        ("position", "inf", "position: value 0 is inf"),
        ("position", "NaN", "position: value 0 is NaN"),
        ("velocity", "-inf", "velocity: value 0 is -inf"),
        ("pressure", "3e38", "pressure: value 0 is"),
        ("kind", "300", "kind: value 0 is 300"),
        ("kind", "-5", "kind: value 0 is -5"),
        ("kind", "2.7", "kind: value 0 is 2.7"),
    ] {
        let d = Scratch::new("view-bad");
        short_run(d.path());
        poke(d.path(), field, value);
        refused(d.path(), &["view", "r"], &["particles_00001.vtu", expect]);
    }
    // A NaN time in the index.
    let d = Scratch::new("view-nan-time");
    short_run(d.path());
    let p = d.path().join("r/particles.pvd");
    let t = std::fs::read_to_string(&p).unwrap();
    let a = t.find("timestep=\"").unwrap() + 10;
    let b = a + t[a..].find('"').unwrap();
    std::fs::write(&p, format!("{}NaN{}", &t[..a], &t[b..])).unwrap();
    refused(
        d.path(),
        &["view", "r"],
        &["particles.pvd", "finite numeric timestep"],
    );
}

#[test]
fn every_k_thins_the_page_and_odd_inputs_are_read() {
    let d = Scratch::new("view-every");
    short_run(d.path());
    harness_ok(d.path(), &["view", "r"]);
    let full = std::fs::read_to_string(d.path().join("r/view.html")).unwrap();
    harness_ok(d.path(), &["view", "r", "--every", "2"]);
    let thin = std::fs::read_to_string(d.path().join("r/view.html")).unwrap();
    assert!(thin.len() < full.len(), "{} vs {}", thin.len(), full.len());
    // A one-line .pvd is as valid as ours.
    let p = d.path().join("r/particles.pvd");
    let one: String = std::fs::read_to_string(&p)
        .unwrap()
        .lines()
        .map(str::trim)
        .collect();
    std::fs::write(&p, one).unwrap();
    harness_ok(d.path(), &["view", "r"]);
    // `view .` is titled after the folder; a stale temporary page is removed.
    std::fs::write(d.path().join("r/.view.html.tmp"), b"stale").unwrap();
    harness_ok(&d.path().join("r"), &["view", "."]);
    let page = std::fs::read_to_string(d.path().join("r/view.html")).unwrap();
    assert!(page.contains("<title>r - "), "{:.300}", page);
    assert!(!d.path().join("r/.view.html.tmp").exists());
    // A file as DIR, a link loop as DIR.
    std::fs::write(d.path().join("afile"), b"x").unwrap();
    refused(d.path(), &["view", "afile"], &["a file, not a folder"]);
    std::os::unix::fs::symlink("loop", d.path().join("loop")).unwrap();
    refused(d.path(), &["view", "loop"], &["not a run folder"]);
}

/// Point 10: past the size cap the page is refused with the stride that
/// fits, and that stride fits.
#[test]
fn the_page_size_is_capped() {
    let d = Scratch::new("view-cap");
    short_run(d.path());
    let r = d.path().join("r");
    let one = harness::commands::view::write_view_capped(&r, 1, usize::MAX)
        .unwrap()
        .1;
    let e = harness::commands::view::write_view_capped(&r, 1, one / 2)
        .unwrap_err()
        .to_string();
    assert!(e.contains("harness view --every"), "{e}");
    let k: usize = e
        .rsplit("--every ")
        .next()
        .unwrap()
        .trim_end_matches('`')
        .parse()
        .unwrap();
    assert!(
        harness::commands::view::write_view_capped(&r, k, one / 2).is_ok(),
        "{e}"
    );
}
