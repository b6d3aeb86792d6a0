//! Reading a run's snapshots back: `particles.pvd` and the ASCII `.vtu`
//! files that [`crate::output::vtk`] writes, with size and value checks.

use super::{MAX_POSITION, MAX_PRESSURE, MAX_SPEED};
use crate::error::HarnessError;
use crate::output::vtk::Points;
use crate::run::job::shown;
use std::path::{Path, PathBuf};

/// One snapshot read back from its `.vtu`.
#[derive(Debug, Clone, PartialEq)]
pub struct VtuFrame {
    /// Time (s), from the `.pvd`.
    pub time: f64,
    /// The particles, as the run wrote them.
    pub points: Points,
}

pub(super) fn bad(path: &Path, why: impl std::fmt::Display) -> HarnessError {
    HarnessError::input(format!("{}: {why}", shown(path)))
}

pub(super) fn read(path: &Path) -> Result<String, HarnessError> {
    crate::output::read_regular_text(path, crate::output::DATA_FILE_LIMIT)
        .map_err(|e| bad(path, format!("cannot read: {e}")))
}

/// The value of attribute `name` in an XML start tag's text.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let a = tag.find(&key)? + key.len();
    let b = tag[a..].find('"')? + a;
    Some(&tag[a..b])
}

/// `(time, file)` of each `<DataSet>` of a `.pvd`, in its order.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>, HarnessError> {
    let text = read(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    // Every `<DataSet .../>` tag, wherever its line breaks fall (a file
    // written on one line is as valid as ours).
    let mut rest = text.as_str();
    while let Some(a) = rest.find("<DataSet") {
        let line = text[..text.len() - rest.len() + a].matches('\n').count();
        let end = rest[a..].find('>').map(|e| a + e + 1).unwrap_or(rest.len());
        let l = &rest[a..end];
        rest = &rest[end..];
        let k = line;
        let t = attr(l, "timestep")
            .and_then(|t| t.parse::<f64>().ok())
            .filter(|t| t.is_finite())
            .ok_or_else(|| {
                bad(
                    path,
                    format!("line {}: DataSet without a finite numeric timestep", k + 1),
                )
            })?;
        let f = attr(l, "file")
            .ok_or_else(|| bad(path, format!("line {}: DataSet without a file", k + 1)))?;
        out.push((
            t,
            base.join(f.replace("&quot;", "\"").replace("&amp;", "&")),
        ));
    }
    if out.is_empty() {
        return Err(bad(path, "no snapshot listed (no <DataSet> line)"));
    }
    Ok(out)
}

/// The numbers of the `<DataArray ... Name="name">` of a `.vtu`.
fn array(text: &str, name: &str, path: &Path) -> Result<Vec<f32>, HarnessError> {
    let key = format!("Name=\"{name}\"");
    let start = text
        .find(&key)
        .ok_or_else(|| bad(path, format!("no DataArray named {name}")))?;
    let open = text[start..]
        .find('>')
        .map(|k| start + k + 1)
        .ok_or_else(|| bad(path, format!("DataArray {name}: unclosed tag")))?;
    let close = text[open..]
        .find("</DataArray>")
        .map(|k| open + k)
        .ok_or_else(|| bad(path, format!("DataArray {name}: no </DataArray>")))?;
    text[open..close]
        .split_ascii_whitespace()
        .map(|w| {
            w.parse::<f32>()
                .map_err(|_| bad(path, format!("DataArray {name}: {w:?} is not a number")))
        })
        .collect()
}

/// Reads one snapshot written by [`crate::output::vtk::vtu`].
pub fn read_vtu(path: &Path, time: f64) -> Result<VtuFrame, HarnessError> {
    let text = read(path)?;
    let p = array(&text, "pressure", path)?;
    let vel = array(&text, "velocity", path)?;
    let kind = array(&text, "kind", path)?;
    let pos = array(&text, "position", path)?;
    let n = p.len();
    if vel.len() != 3 * n || kind.len() != n || pos.len() != 3 * n {
        return Err(bad(
            path,
            format!(
                "array lengths disagree: {n} pressures, {} velocity and {} position components, {} kinds",
                vel.len(),
                pos.len(),
                kind.len()
            ),
        ));
    }
    // Values no run writes (non-finite, absurd, a kind that is not one)
    // would turn the page's scales into nonsense.
    let check = |name: &str, v: &[f32], lim: f32| -> Result<(), HarnessError> {
        match v.iter().position(|x| !(x.is_finite() && x.abs() <= lim)) {
            Some(i) => Err(bad(
                path,
                format!(
                    "{name}: value {i} is {} (must be finite, at most {lim:e} in size)",
                    v[i]
                ),
            )),
            None => Ok(()),
        }
    };
    check("position", &pos, MAX_POSITION)?;
    check("velocity", &vel, MAX_SPEED)?;
    check("pressure", &p, MAX_PRESSURE)?;
    if let Some(i) = kind
        .iter()
        .position(|k| !(k.fract() == 0.0 && (0.0..=3.0).contains(k)))
    {
        return Err(bad(
            path,
            format!(
                "kind: value {i} is {} (0 fluid, 1 wall, 2 dummy, 3 rigid)",
                kind[i]
            ),
        ));
    }
    let points = Points {
        x: pos.iter().step_by(3).copied().collect(),
        y: pos.iter().skip(1).step_by(3).copied().collect(),
        u: vel.iter().step_by(3).copied().collect(),
        v: vel.iter().skip(1).step_by(3).copied().collect(),
        p,
        kind: kind.iter().map(|&k| k as u8).collect(),
    };
    Ok(VtuFrame { time, points })
}
