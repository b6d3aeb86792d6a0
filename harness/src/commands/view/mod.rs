//! `harness view DIR`: one self-contained `DIR/view.html` (no network, no
//! external script) that plays a run's snapshots on a canvas.
//!
//! The snapshots are read back from the run's own VTK files
//! (`particles.pvd`, `vtk/*.vtu`, ASCII as [`crate::output::vtk`] writes
//! them), the history from `gauges.csv` (plate, block: the transducer
//! readings) or `front.csv` (dam break: the front), the key numbers from
//! `summary.json`. The particles are embedded quantised, in base64: per
//! frame `n` (u32), then `x`, `y` (u16 over the run's bounding box), `p`
//! (u16 over the run's pressure range), `u`, `v` (i16 over the largest
//! speed) and `kind` (u8), little-endian. A frame is about 11 bytes a
//! particle, 15 with base64.

use crate::error::HarnessError;
use crate::output::write_file;
use crate::run::job::shown;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

mod vtk;

use vtk::{bad, read};
pub use vtk::{read_pvd, read_vtu, VtuFrame};

/// The page; `__TITLE__`, `__META__` and `__DATA__` are replaced, in one
/// pass over the template (a folder name holding a placeholder's text is
/// text, never a placeholder).
const PAGE: &str = include_str!("view.html");

/// Largest `|x|`, `|y|` read from a snapshot (m).
pub const MAX_POSITION: f32 = 1.0e6;
/// Largest speed component read (m/s).
pub const MAX_SPEED: f32 = 1.0e6;
/// Largest `|p|` read (Pa): a hundred times the highest impact pressures.
pub const MAX_PRESSURE: f32 = 1.0e12;
/// The page's size cap (bytes): a browser loads it whole; larger runs
/// need `--every K`.
pub const PAGE_CAP: usize = 200_000_000;

/// The template with each placeholder replaced by its value, in one pass.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    loop {
        let next = values
            .iter()
            .filter_map(|(k, v)| rest.find(k).map(|i| (i, *k, *v)))
            .min_by_key(|x| x.0);
        match next {
            Some((i, k, v)) => {
                out.push_str(&rest[..i]);
                out.push_str(v);
                rest = &rest[i + k.len()..];
            }
            None => {
                out.push_str(rest);
                return out;
            }
        }
    }
}

/// JSON text safe inside a `<script>` element: `<`, `>` and `&` as
/// `\u` escapes (still the same JSON), so no content can close the element
/// or open a comment.
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// Standard base64 (RFC 4648, with padding).
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= c.len() {
                o.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                o.push('=');
            }
        }
    }
    o
}

/// The quantised particle data of `frames` and the scales to undo it.
fn pack(frames: &[VtuFrame]) -> (Vec<u8>, Value) {
    let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
    let (mut p0, mut p1, mut vm) = (0.0f32, 0.0f32, 0.0f32);
    for f in frames.iter().map(|f| &f.points) {
        for i in 0..f.p.len() {
            x0 = x0.min(f.x[i]);
            x1 = x1.max(f.x[i]);
            y0 = y0.min(f.y[i]);
            y1 = y1.max(f.y[i]);
            if f.p[i].is_finite() {
                p0 = p0.min(f.p[i]);
                p1 = p1.max(f.p[i]);
            }
            if f.kind[i] == 0 {
                vm = vm.max(f.u[i].hypot(f.v[i]));
            }
        }
    }
    if !(x1 > x0) {
        (x0, x1) = (0.0, 1.0);
    }
    if !(y1 > y0) {
        (y0, y1) = (0.0, 1.0);
    }
    if !(p1 > p0) {
        p1 = p0 + 1.0;
    }
    let vm = if vm > 0.0 { vm } else { 1.0 };
    let q16 = |v: f32, lo: f32, hi: f32| {
        (((v - lo) / (hi - lo)).clamp(0.0, 1.0) * 65535.0).round() as u16
    };
    let qs = |v: f32| ((v / vm).clamp(-1.0, 1.0) * 32767.0).round() as i16;
    let mut b = Vec::new();
    for f in frames.iter().map(|f| &f.points) {
        let n = f.p.len();
        b.extend_from_slice(&(n as u32).to_le_bytes());
        for &x in &f.x {
            b.extend_from_slice(&q16(x, x0, x1).to_le_bytes());
        }
        for &y in &f.y {
            b.extend_from_slice(&q16(y, y0, y1).to_le_bytes());
        }
        for &p in &f.p {
            let p = if p.is_finite() { p } else { 0.0 };
            b.extend_from_slice(&q16(p, p0, p1).to_le_bytes());
        }
        for &u in &f.u {
            b.extend_from_slice(&qs(u).to_le_bytes());
        }
        for &v in &f.v {
            b.extend_from_slice(&qs(v).to_le_bytes());
        }
        b.extend_from_slice(&f.kind);
    }
    let scales = json!({"x0": x0, "x1": x1, "y0": y0, "y1": y1, "p0": p0, "p1": p1, "vmax": vm});
    (b, scales)
}

/// The history drawn under the particles: `(label, unit, times, series)`.
fn history(dir: &Path) -> Result<Value, HarnessError> {
    let (path, kind) = if dir.join("gauges.csv").is_file() {
        (dir.join("gauges.csv"), "gauges")
    } else if dir.join("front.csv").is_file() {
        (dir.join("front.csv"), "front")
    } else {
        return Ok(Value::Null);
    };
    let text = read(&path)?;
    // `#` lines are comments (the run line of our own CSVs).
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name);
    let t_col = col("time_s")
        .or_else(|| col("t_s"))
        .ok_or_else(|| bad(&path, "no time_s (or t_s) column"))?;
    // The transducer readings when there are any, else the raw gauges;
    // the front for the dam break.
    let mut cols: Vec<(String, usize)> = Vec::new();
    if kind == "front" {
        if let Some(c) = col("z_m") {
            cols.push(("front z (m)".into(), c));
        }
    } else {
        for g in 0.. {
            match col(&format!("gauge{g}_sensor_pa")).or_else(|| col(&format!("gauge{g}_pa"))) {
                Some(c) => cols.push((format!("gauge {g} (Pa)"), c)),
                None => break,
            }
        }
    }
    let mut t = Vec::new();
    let mut series: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let num = |c: usize| -> Result<f64, HarnessError> {
            f.get(c).and_then(|v| v.parse::<f64>().ok()).ok_or_else(|| {
                bad(
                    &path,
                    format!("line {}: column {} is not a number", k + 2, c + 1),
                )
            })
        };
        t.push(num(t_col)?);
        for (s, (_, c)) in series.iter_mut().zip(&cols) {
            // NaN (the dam break's front before it exists) becomes null.
            s.push(num(*c)?);
        }
    }
    Ok(json!({
        "source": shown(&path),
        "labels": cols.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
        "t": t,
        "series": series.iter().map(|s| s.iter().map(|v| if v.is_finite() { json!(v) } else { Value::Null }).collect::<Vec<_>>()).collect::<Vec<_>>(),
    }))
}

/// The key numbers of `summary.json`, as `(label, value)` lines.
fn key_numbers(dir: &Path) -> Result<Vec<(String, String)>, HarnessError> {
    let path = dir.join("summary.json");
    if !path.is_file() {
        return Ok(Vec::new());
    }
    let v: Value =
        serde_json::from_str(&read(&path)?).map_err(|e| bad(&path, format!("not JSON: {e}")))?;
    let mut out = Vec::new();
    let mut put = |k: &str, v: String| out.push((k.to_string(), v));
    let num = |v: &Value| match (v.as_u64(), v.as_f64()) {
        (Some(n), _) => n.to_string(),
        (None, Some(x)) => format!("{x:.4}"),
        _ => v
            .as_str()
            .map(str::to_string)
            .unwrap_or_else(|| v.to_string()),
    };
    if let Some(c) = v.get("case") {
        put("case", c.as_str().unwrap_or("").to_string());
    }
    if let Some(gs) = v.get("gauges").and_then(Value::as_array) {
        for g in gs {
            let k = g.get("index").map(num).unwrap_or_default();
            put(
                &format!("gauge {k} Cp"),
                format!(
                    "{} (reference {}, deviation {} %; P_max {} Pa at t = {} s)",
                    g.get("cp").map(num).unwrap_or_default(),
                    g.get("reference_cp").map(num).unwrap_or_default(),
                    g.get("deviation_percent").map(num).unwrap_or_default(),
                    g.get("p_max_pa").map(num).unwrap_or_default(),
                    g.get("t_max_s").map(num).unwrap_or_default()
                ),
            );
        }
    }
    if let Some(o) = v.get("overall") {
        put(
            "overall Cp",
            format!(
                "{} at gauge {}",
                o.get("cp").map(num).unwrap_or_default(),
                o.get("gauge").map(num).unwrap_or_default()
            ),
        );
    }
    if let Some(pk) = v.get("peak_particle").filter(|p| !p.is_null()) {
        let r = pk.get("reference").cloned().unwrap_or(Value::Null);
        put(
            "Table 2 (fluid velocity at the peak)",
            format!(
                "MPS u = {}, v = {} m/s; reference u = {}, v = {} m/s ({})",
                pk.get("u_m_s").map(num).unwrap_or_default(),
                pk.get("v_m_s").map(num).unwrap_or_default(),
                r.get("u_m_s").map(num).unwrap_or_else(|| "-".into()),
                r.get("v_m_s").map(num).unwrap_or_else(|| "-".into()),
                r.get("source")
                    .and_then(Value::as_str)
                    .unwrap_or("no Table 2 row for this angle")
            ),
        );
    }
    for (key, label) in [
        ("impact_peak_pa", "impact peak (Pa)"),
        (
            "rms_relative_percent",
            "front: rms deviation from Martin & Moyce (%)",
        ),
        ("particles", "particles"),
        ("steps", "steps"),
    ] {
        if let Some(x) = v.get(key).filter(|x| !x.is_null()) {
            put(label, num(x));
        }
    }
    if let Some(r) = v.get("run") {
        for (key, label) in [
            ("steps", "steps"),
            ("time_s", "simulated time (s)"),
            ("wall_seconds", "wall time (s)"),
        ] {
            if let Some(x) = r.get(key) {
                put(label, num(x));
            }
        }
    }
    Ok(out)
}

/// Writes `dir/view.html`; returns its path and size in bytes.
pub fn write_view(dir: &Path, every: usize) -> Result<(PathBuf, usize), HarnessError> {
    write_view_capped(dir, every, PAGE_CAP)
}

/// [`write_view`] with the size cap `cap` (bytes).
pub fn write_view_capped(
    dir: &Path,
    every: usize,
    cap: usize,
) -> Result<(PathBuf, usize), HarnessError> {
    match std::fs::metadata(dir) {
        Err(e) => return Err(bad(dir, format!("not a run folder: {e}"))),
        Ok(m) if !m.is_dir() => return Err(bad(dir, "not a run folder: a file, not a folder")),
        Ok(_) => {}
    }
    // A temporary page left by a killed run of `view` (its own name).
    let _ = std::fs::remove_file(crate::output::temp_name(&dir.join("view.html")));
    let pvd = dir.join("particles.pvd");
    if !pvd.is_file() {
        return Err(bad(
            &pvd,
            "missing: not the output folder of a run (harness plate, block, dambreak, run)",
        ));
    }
    let all = read_pvd(&pvd)?;
    let last = all.len() - 1;
    let entries: Vec<&(f64, PathBuf)> = all
        .iter()
        .enumerate()
        .filter(|(k, _)| k % every == 0 || *k == last)
        .map(|e| e.1)
        .collect();
    let frames: Vec<VtuFrame> = entries
        .iter()
        .map(|(t, f)| read_vtu(f, *t))
        .collect::<Result<_, _>>()?;
    // About 15 bytes a particle of a frame in base64 (see the module docs).
    let estimate: usize = frames.iter().map(|f| 15 * f.points.len() + 8).sum();
    if estimate > cap {
        // The frames that fit, the first and the last always among them.
        let per = estimate / frames.len().max(1);
        let fit = cap / per.max(1);
        let n = all.len();
        let hint = if fit >= 2 {
            let k = n.div_ceil(fit - 1).max(every + 1);
            format!("show every {k}-th with `harness view --every {k}`")
        } else {
            "even two snapshots exceed it".to_string()
        };
        return Err(bad(
            dir,
            format!(
                "the page would be about {:.1} MB ({} snapshots), more than the {:.1} MB a browser loads well: {hint}",
                estimate as f64 / 1e6,
                frames.len(),
                cap as f64 / 1e6
            ),
        ));
    }
    let (bytes, scales) = pack(&frames);
    // The folder's own name, also for `.` and `..`.
    let title = std::fs::canonicalize(dir)
        .ok()
        .and_then(|d| d.file_name().map(|n| n.to_string_lossy().into_owned()))
        .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "run".into());
    let meta = json!({
        "title": title,
        "l0": spacing(dir, &frames),
        "times": frames.iter().map(|f| f.time).collect::<Vec<_>>(),
        "counts": frames.iter().map(|f| f.points.len()).collect::<Vec<_>>(),
        "scales": scales,
        "history": history(dir)?,
        "numbers": key_numbers(dir)?,
    });
    let meta_text = script_safe(
        &serde_json::to_string(&meta)
            .map_err(|e| HarnessError::runtime(format!("view: cannot encode: {e}")))?,
    );
    let html = fill(
        PAGE,
        &[
            ("__TITLE__", &html_escape(&title)),
            ("__META__", &meta_text),
            ("__DATA__", &base64(&bytes)),
        ],
    );
    let out = dir.join("view.html");
    write_file(&out, html.as_bytes())?;
    Ok((out, html.len()))
}

/// The particle spacing (m): `l0_m` of `summary.json` (its `config`, or
/// top level), else the median distance between consecutive particles of
/// the first snapshot (the builders lay lattices in index order).
fn spacing(dir: &Path, frames: &[VtuFrame]) -> f64 {
    if let Some(v) =
        crate::output::read_regular_text(&dir.join("summary.json"), crate::output::DATA_FILE_LIMIT)
            .ok()
            .and_then(|t| serde_json::from_str::<Value>(&t).ok())
    {
        let l0 = v
            .get("config")
            .and_then(|c| c.get("l0_m"))
            .or_else(|| v.get("l0_m"))
            .and_then(Value::as_f64);
        if let Some(l0) = l0.filter(|l| *l > 0.0) {
            return l0;
        }
    }
    let Some(f) = frames.first().map(|f| &f.points) else {
        return 0.01;
    };
    let mut d: Vec<f32> = (1..f.x.len())
        .map(|i| (f.x[i] - f.x[i - 1]).hypot(f.y[i] - f.y[i - 1]))
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return 0.01;
    }
    d.sort_by(f32::total_cmp);
    d[d.len() / 2] as f64
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `harness view DIR`.
pub fn view_command(dir: &Path, every: usize) -> Result<(), HarnessError> {
    let (path, size) = write_view(dir, every)?;
    say!(
        "harness: wrote {} ({:.2} MB, self-contained: open it in a browser)",
        shown(&path),
        size as f64 / 1e6
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }

    #[test]
    fn a_written_vtu_reads_back() {
        let dir = std::env::temp_dir().join(format!("mps-view-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = "<VTKFile><UnstructuredGrid><Piece NumberOfPoints=\"2\" NumberOfCells=\"2\">\
            <PointData><DataArray type=\"Float32\" Name=\"pressure\" format=\"ascii\">\n1.5\n-2\n</DataArray>\
            <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n0.1 0.2 0\n0.3 0.4 0\n</DataArray>\
            <DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n0\n3\n</DataArray></PointData>\
            <Points><DataArray type=\"Float32\" Name=\"position\" NumberOfComponents=\"3\" format=\"ascii\">\n1 2 0\n3 4 0\n</DataArray></Points>\
            </Piece></UnstructuredGrid></VTKFile>";
        let p = dir.join("a.vtu");
        std::fs::write(&p, text).unwrap();
        let f = read_vtu(&p, 0.5).unwrap().points;
        assert_eq!(
            (f.x, f.y, f.u, f.v),
            (
                vec![1.0, 3.0],
                vec![2.0, 4.0],
                vec![0.1, 0.3],
                vec![0.2, 0.4]
            )
        );
        assert_eq!((f.p, f.kind), (vec![1.5, -2.0], vec![0, 3]));
        // A short array is refused with the file's name.
        std::fs::write(&p, text.replace("\n0\n3\n", "\n0\n")).unwrap();
        let e = read_vtu(&p, 0.5).unwrap_err().to_string();
        assert!(e.contains("a.vtu") && e.contains("disagree"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
