//! The snapshot figures and the viewer (issue 14): every run writes its
//! SVG panels, each holding one particle mark per active particle; `harness
//! view` writes one self-contained page under 10 MB; and (ignored by
//! default, run by `.ci/run` after it installs Chromium) the page renders
//! in headless Chromium without an error, showing the expected colours
//! where the particles are.
mod common;

use common::harness_ok as run;
use common::{harness, run_in_scratch, stderr, words, Scratch};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The repository's plate case (`common::copy_cases`) with the plate
/// touching the water (gap 0), so that a run of a few milliseconds has its
/// impact.
fn touching_cases(dir: &Path) -> PathBuf {
    let to = dir.join("cases");
    common::copy_cases(&to);
    let plate = to.join("plate.toml");
    let text = std::fs::read_to_string(&plate).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("gap_m"))
        .expect("plate.toml has gap_m")
        .to_string();
    std::fs::write(&plate, text.replace(&line, "gap_m = 0.0")).unwrap();
    to
}

/// The `(data-particles, circles)` of each particle group of an SVG.
fn groups(svg: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(k) = rest.find("<g class=\"particles\"") {
        let g = &rest[k..];
        let tag_end = g.find('>').unwrap();
        let n: usize = g[..tag_end]
            .split("data-particles=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse().ok())
            .expect("data-particles");
        let close = g.find("</g>").unwrap();
        out.push((n, g[..close].matches("<circle").count()));
        rest = &g[close..];
    }
    out
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Active particles at the end of a run: all but those out of the domain.
fn active(summary: &Value) -> usize {
    let total = summary["counts"]["total"]
        .as_u64()
        .or_else(|| summary["particles"].as_u64())
        .unwrap();
    let out = summary["run"]["fluid_particles_out_of_domain"]
        .as_u64()
        .or_else(|| summary["fluid_particles_out_of_domain"].as_u64())
        .unwrap();
    (total - out) as usize
}

fn check_svg(path: &Path, panels: usize, active: usize) {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"),
        "{}",
        path.display()
    );
    let g = groups(&svg);
    assert_eq!(g.len(), panels, "{}: panels", path.display());
    for (n, circles) in g {
        assert_eq!(
            circles,
            n,
            "{}: marks against data-particles",
            path.display()
        );
        assert_eq!(
            n,
            active,
            "{}: marks against the active particles",
            path.display()
        );
    }
    // Nothing but particles is drawn as a circle.
    assert_eq!(svg.matches("<circle").count(), panels * active);
}

/// A short plate run at 2 deg from contact; returns its folder.
fn plate_run(dir: &Path) -> PathBuf {
    let cases = touching_cases(dir);
    let so = run(
        dir,
        &[
            "--cases",
            cases.to_str().unwrap(),
            "plate",
            "2deg",
            "--end-time",
            "0.002",
            "--output-interval",
            "0.00025",
            "--out",
            "plate_2deg",
            "--quiet",
        ],
    );
    assert!(
        so.contains("snapshots/peak.svg") && so.contains("harness view"),
        "{so}"
    );
    dir.join("plate_2deg")
}

#[test]
fn the_plate_writes_its_peak_and_impact_figures_and_a_viewer() {
    let dir = Scratch::new("snap-plate");
    let out = plate_run(dir.path());
    let summary = json(&out.join("summary.json"));
    let n = active(&summary);
    assert_eq!(n, 11528);
    check_svg(&out.join("snapshots/peak.svg"), 1, n);
    check_svg(&out.join("snapshots/impact.svg"), 4, n);
    // The peak figure's caption carries the overall Cp of the summary.
    let peak = std::fs::read_to_string(out.join("snapshots/peak.svg")).unwrap();
    let cp = summary["overall"]["cp"].as_f64().unwrap();
    assert!(
        peak.contains(&format!("Cp = {cp:.2}")),
        "Cp {cp:.2} not in the caption"
    );
    // The PNG decodes, 800 px wide.
    let dec = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out.join("snapshots/peak.png")).unwrap(),
    ));
    assert_eq!(dec.read_info().unwrap().info().width, 800);

    // The viewer: one file, under 10 MB, nothing loaded from elsewhere.
    let so = run(dir.path(), &["view", "plate_2deg"]);
    assert!(so.contains("view.html"), "{so}");
    let html = std::fs::read_to_string(out.join("view.html")).unwrap();
    assert!(html.len() < 10_000_000, "{} bytes", html.len());
    for banned in [" src=", "http://", "https://", "<link", "@import"] {
        assert!(!html.contains(banned), "view.html contains {banned:?}");
    }
    // Every snapshot of the run is in it, with its particle count.
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let snaps = pvd.matches("<DataSet").count();
    let counts = format!("\"counts\":[{}]", vec![n.to_string(); snaps].join(","));
    assert!(html.contains(&counts), "{snaps} snapshots of {n} particles");
}

#[test]
fn view_refuses_a_folder_without_a_run_and_writes_nothing() {
    let dir = Scratch::new("view-bad");
    std::fs::create_dir_all(dir.path().join("empty")).unwrap();
    let o = harness(dir.path(), &["view", "empty"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("particles.pvd") && e.contains("missing"), "{e}");
    assert!(!dir.path().join("empty/view.html").exists());
    let o = harness(dir.path(), &["view", "nowhere"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn the_block_and_the_dam_break_write_their_panels() {
    let (dir, _) = run_in_scratch(
        "snap-block",
        "block 1000 --end-time 0.06 --output-interval 0.01 --out b --quiet",
    );
    let b = dir.path().join("b");
    // Frames every 0.01 s from 0 to 0.06: six of the seven.
    check_svg(
        &b.join("snapshots/drop.svg"),
        6,
        active(&json(&b.join("summary.json"))),
    );
    run(
        dir.path(),
        &["dambreak", "--end-time", "0.1", "--out", "d", "--quiet"],
    );
    let d = dir.path().join("d");
    // The Martin & Moyce points up to T = 0.1 s * sqrt(2 g / a) = 1.40: two.
    check_svg(
        &d.join("snapshots/front.svg"),
        2,
        active(&json(&d.join("summary.json"))),
    );
    let svg = std::fs::read_to_string(d.join("snapshots/front.svg")).unwrap();
    assert!(
        svg.contains("point at T = 0.832") && svg.contains("point at T = 1.219"),
        "captions"
    );
}

// ------------------------------------------------------------ in a browser

fn chromium() -> PathBuf {
    let p = std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    assert!(
        p.is_file(),
        "{} missing: install Debian's chromium (bash scripts/install-browser.sh)",
        p.display()
    );
    p
}

/// The options of every headless Chromium run (before its profile folder).
const CHROMIUM_OPTIONS: &str = "--headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --force-device-scale-factor=1 --window-size=1000,1300 --virtual-time-budget=10000";

fn headless(profile: &Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(chromium())
        .args(words(CHROMIUM_OPTIONS))
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .expect("run chromium")
}

fn data_attr(dom: &str, tag: &str, name: &str) -> String {
    let t = &dom[dom
        .find(tag)
        .unwrap_or_else(|| panic!("{tag} not in the DOM"))..];
    let t = &t[..t.find('>').unwrap()];
    let key = format!("data-{name}=\"");
    let a = t
        .find(&key)
        .unwrap_or_else(|| panic!("{tag}: no data-{name}: {t}"))
        + key.len();
    t[a..a + t[a..].find('"').unwrap()].to_string()
}

fn nums(s: &str) -> Vec<f64> {
    s.split(',').map(|v| v.parse().unwrap()).collect()
}

#[test]
#[ignore = "needs Chromium: .ci/run installs it and runs this with --ignored"]
fn the_viewer_renders_in_headless_chromium() {
    let dir = Scratch::new("view-browser");
    let out = plate_run(dir.path());
    run(dir.path(), &["view", "plate_2deg"]);
    let pvd = harness::commands::view::read_pvd(&out.join("particles.pvd")).unwrap();
    let last = pvd.len() - 1;
    let url = format!(
        "file://{}#frame={last}&colour=kind",
        out.join("view.html").display()
    );
    let profile = dir.path().join("profile");

    // The page ran to its end without an error.
    let o = headless(&profile, &["--dump-dom", &url]);
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(
        data_attr(&dom, "<body", "status"),
        "drawn",
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(data_attr(&dom, "<body", "errors"), "0", "{dom:.2000}");
    assert_eq!(
        data_attr(&dom, "<canvas id=\"view\"", "frame"),
        last.to_string()
    );
    let t = nums(&data_attr(&dom, "<canvas id=\"view\"", "transform"));
    let rect = nums(&data_attr(&dom, "<canvas id=\"view\"", "rect"));

    // It plays: started from the first snapshot, the timer has moved it on
    // (virtual time: the budget runs the 250 ms timer many times).
    let play = format!("file://{}#frame=0&play=1", out.join("view.html").display());
    let o = headless(&profile, &["--dump-dom", &play]);
    let dom2 = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(data_attr(&dom2, "<body", "errors"), "0");
    let played: u32 = data_attr(&dom2, "<body", "played").parse().unwrap();
    assert!(played >= 2, "played {played} frames");
    assert!(
        dom2.contains(">pause</button>"),
        "the play button does not read pause"
    );

    // The screenshot.
    let shot = dir.path().join("shot.png");
    let o = headless(
        &profile,
        &[&format!("--screenshot={}", shot.display()), &url],
    );
    assert!(
        shot.is_file(),
        "no screenshot: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut r = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = |x: f64, y: f64| {
        let (x, y) = (x.round() as usize, y.round() as usize);
        let o = (y * info.width as usize + x) * ch;
        (buf[o], buf[o + 1], buf[o + 2])
    };
    // The canvas content (inside its 1 px border) is not blank.
    let (x0, y0, w, h) = (rect[0] + 1.0, rect[1] + 1.0, rect[2] - 2.0, rect[3] - 2.0);
    assert!(
        x0 + w <= info.width as f64 && y0 + h <= info.height as f64,
        "canvas outside the screenshot"
    );
    let mut inked = 0usize;
    let mut all = 0usize;
    for j in (0..h as usize).step_by(3) {
        for i in (0..w as usize).step_by(3) {
            all += 1;
            inked += usize::from(px(x0 + i as f64, y0 + j as f64) != (255, 255, 255));
        }
    }
    assert!(
        inked * 4 > all,
        "canvas mostly blank: {inked} of {all} samples inked"
    );

    // Known regions: where the last snapshot has a deep fluid particle the
    // page shows the fluid's colour, where it has a wall particle the wall's.
    let f = harness::commands::view::read_vtu(&pvd[last].1, pvd[last].0)
        .unwrap()
        .points;
    let near = |c: (u8, u8, u8), want: (u8, u8, u8)| {
        (c.0 as i32 - want.0 as i32).abs() <= 6
            && (c.1 as i32 - want.1 as i32).abs() <= 6
            && (c.2 as i32 - want.2 as i32).abs() <= 6
    };
    let at = |i: usize| {
        px(
            x0 + f.x[i] as f64 * t[0] + t[1],
            y0 + f.y[i] as f64 * t[2] + t[3],
        )
    };
    let mid = (f.x.iter().cloned().fold(f32::MAX, f32::min)
        + f.x.iter().cloned().fold(f32::MIN, f32::max))
        / 2.0;
    let deep = (0..f.p.len())
        .filter(|&i| f.kind[i] == 0)
        .min_by(|&a, &b| {
            let ka = (f.y[a], (f.x[a] - mid).abs());
            let kb = (f.y[b], (f.x[b] - mid).abs());
            ka.partial_cmp(&kb).unwrap()
        })
        .unwrap();
    assert!(
        near(at(deep), (31, 119, 180)),
        "fluid at ({}, {}) shows {:?}",
        f.x[deep],
        f.y[deep],
        at(deep)
    );
    let wall = (0..f.p.len())
        .filter(|&i| f.kind[i] == 1)
        .min_by(|&a, &b| f.y[a].partial_cmp(&f.y[b]).unwrap())
        .unwrap();
    assert!(near(at(wall), (176, 176, 176)), "wall shows {:?}", at(wall));
}

/// Issue 24, point 5: a folder name holding the page's own placeholders
/// and markup is text on the page: it renders without an error in
/// Chromium and the name appears escaped.
#[test]
#[ignore = "needs Chromium: .ci/run installs it and runs this with --ignored"]
fn a_hostile_folder_name_cannot_alter_the_page() {
    let dir = Scratch::new("view-hostile");
    let out = plate_run(dir.path());
    let name = "x__DATA____META____TITLE__<!--<script>alert(1)&amp;\"";
    let hostile = dir.path().join(name);
    std::fs::rename(&out, &hostile).unwrap();
    run(dir.path(), &["view", name]);
    let html = std::fs::read_to_string(hostile.join("view.html")).unwrap();
    assert!(!html.contains("<!--<script>"), "unescaped name in the page");
    let url = format!("file://{}", hostile.join("view.html").display()).replace('#', "%23");
    let o = headless(
        &dir.path().join("profile"),
        &[
            "--dump-dom",
            &url.replace('<', "%3C")
                .replace('>', "%3E")
                .replace('&', "%26"),
        ],
    );
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(data_attr(&dom, "<body", "status"), "drawn", "{:.3000}", dom);
    assert_eq!(data_attr(&dom, "<body", "errors"), "0");
}
