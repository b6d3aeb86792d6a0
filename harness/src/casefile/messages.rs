//! Error messages of case files: `file:line: table.key: reason`, the line
//! from the parsed document's spans; TOML syntax and schema errors; and
//! the core's typed errors mapped to the key that sets the value.

use super::spans::{line_of, Spans};
use crate::error::HarnessError;
use mps_core::Param;
use std::path::Path;

/// An error about `table.key` of the file at `path`, with its line: the
/// key's, or its table's when the key is not in the file.
pub fn key_error(path: &Path, text: &str, table: &str, key: &str, reason: &str) -> HarnessError {
    // The key's line; for a key not in the file, its table's header (or
    // line 1 when the table is missing too).
    let spans = Spans::of(text);
    let line = spans
        .nearest_key_line(table, key)
        .or_else(|| spans.table_line(table))
        .unwrap_or(1);
    let loc = format!("{}:{}", path.display(), line);
    let key = spans.resolve(table, key);
    HarnessError::input(format!("{loc}: {table}.{key}: {reason}"))
}

/// A case file (its path and text), to check its values key by key.
#[derive(Clone, Copy)]
pub(super) struct Source<'a> {
    path: &'a Path,
    text: &'a str,
}

impl<'a> Source<'a> {
    /// The file at `path`, whose text is `text`.
    pub(super) fn new(path: &'a Path, text: &'a str) -> Self {
        Source { path, text }
    }

    /// Its table `name`, whose keys to check.
    pub(super) fn table(self, name: &'a str) -> Table<'a> {
        Table { file: self, name }
    }
}

/// A table of a case file: each check of a key that fails is the
/// [`key_error`] of that key.
#[derive(Clone, Copy)]
pub(super) struct Table<'a> {
    file: Source<'a>,
    name: &'a str,
}

impl Table<'_> {
    /// `Ok` when `ok` holds, else `table.key: reason`.
    pub(super) fn require(self, ok: bool, key: &str, reason: &str) -> Result<(), HarnessError> {
        if ok {
            Ok(())
        } else {
            let Source { path, text } = self.file;
            Err(key_error(path, text, self.name, key, reason))
        }
    }

    /// That `v` (the value of `key`) is finite and `>= 0`.
    pub(super) fn non_negative(self, v: f64, key: &str) -> Result<(), HarnessError> {
        self.require(v.is_finite() && v >= 0.0, key, "must be finite and >= 0")
    }

    /// That `v` (the value of `key`) is finite and `> 0`.
    pub(super) fn positive(self, v: f64, key: &str) -> Result<(), HarnessError> {
        self.require(v.is_finite() && v > 0.0, key, "must be finite and > 0")
    }
}

/// Turns a TOML syntax error into `file:line:column: reason`, and a schema
/// error (missing, unknown or mistyped key) into `file:line: table.key: reason`.
pub(super) fn toml_error(
    path: &Path,
    text: &str,
    e: &toml::de::Error,
    syntax: bool,
) -> HarnessError {
    let mut msg = e.message().trim().replace('\n', " ");
    if msg.is_empty() {
        // The parser gives no words for some characters (a control
        // character in a comment, a lone carriage return): name them.
        msg = match e
            .span()
            .and_then(|sp| text.get(sp.start..))
            .and_then(|r| r.chars().next())
        {
            Some('\r') => "a carriage return must be followed by a line feed".to_string(),
            Some(c) if c.is_control() => {
                format!("control character U+{:04X} is not allowed", c as u32)
            }
            Some(c) => format!("unexpected character `{c}`"),
            None => "unexpected end of the file".to_string(),
        };
    }
    let Some(span) = e.span() else {
        return HarnessError::input(format!("{}: {msg}", path.display()));
    };
    let line = line_of(text, span.start);
    if syntax {
        let col = span.start
            - text[..span.start.min(text.len())]
                .rfind('\n')
                .map(|i| i + 1)
                .unwrap_or(0)
            + 1;
        return HarnessError::input(format!(
            "{}:{line}:{col}: malformed TOML: {msg}",
            path.display()
        ));
    }
    let (table, key) = Spans::of(text).at(span.start);
    let missing = msg
        .strip_prefix("missing field `")
        .and_then(|r| r.split('`').next().map(str::to_string));
    let unknown = msg
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next().map(str::to_string));
    let field = match (missing.or(unknown), table, key) {
        // A missing key is reported on its table's header (or line 1 for
        // a missing table); an unknown key on its own line.
        (Some(m), Some(t), _) if t != m => format!("{t}.{m}"),
        (Some(m), _, _) => m,
        (None, Some(t), Some(k)) => format!("{t}.{k}"),
        (None, None, Some(k)) => k,
        (None, Some(t), None) => format!("[{t}]"),
        (None, None, None) => "(document)".to_string(),
    };
    HarnessError::input(format!("{}:{line}: {field}: {msg}", path.display()))
}

/// The case file's key (`table`, `key`) of a core parameter, `None` for a
/// parameter no key sets (a builder's internal check): the solver's from
/// the core ([`Param::config_key`]), the builders' here (the test below
/// fails for a parameter that neither maps).
/// `body` is the table of the case's body or water (`plate`, `block`,
/// `column`, `water`).
fn core_key(name: Param, body: &'static str) -> Option<(&'static str, &'static str)> {
    if let Some(k) = name.config_key() {
        return Some(k);
    }
    let k = match name {
        // The grid domain is derived from the tank's height.
        Param::DomainXmin | Param::DomainYmin | Param::DomainXmax | Param::DomainYmax => {
            ("tank", "side_height_l0")
        }
        Param::TankWallLayers => ("tank", "wall_layers"),
        Param::TankInnerWidth => ("tank", "inner_width_l0"),
        Param::FluidNx => ("fluid", "nx"),
        Param::Gap => (body, "gap_m"),
        Param::Headroom => (body, "headroom_m"),
        Param::BodySize => (body, "nx"),
        Param::AngleDeg => ("plate", "angle_deg"),
        Param::Velocity | Param::BodyVelocity => (
            if body == "wedge" { "wedge" } else { "plate" },
            "velocity_m_s",
        ),
        Param::Density | Param::BodyDensity => ("block", "densities_kg_m3"),
        Param::GaugePosition => ("plate", "gauges_m"),
        Param::GaugeFace => ("plate", "sensor_face_m"),
        Param::GaugeTimeConstant => ("plate", "sensor_time_constant_s"),
        Param::Width => (body, "width"),
        Param::TankWidths => ("column", "tank_widths"),
        Param::Deadrise => ("wedge", "deadrise_deg"),
        Param::WedgeWidth => ("wedge", "half_width_m"),
        // Set by the builders, not by a key (BodyPosition, CellSize,
        // CoarseLevel, Kind, Particle, Re, Row, TriangularPool: the test
        // below counts them), or mapped by the core above.
        _ => return None,
    };
    Some(k)
}

/// Maps an error of the core (validation or builder) to the case file's key.
pub fn core_error(
    path: &Path,
    text: &str,
    body_table: &'static str,
    e: &mps_core::Error,
    override_note: Option<(Param, &str)>,
) -> HarnessError {
    match *e {
        mps_core::Error::InvalidParameter { name, reason } => {
            if let Some((core_name, what)) = override_note {
                if core_name == name {
                    return HarnessError::input(format!("{what}: {reason} (file {})", path.display()));
                }
            }
            let Some((t, k)) = core_key(name, body_table) else {
                return HarnessError::input(format!("{}: `{name}`: {reason}", path.display()));
            };
            if name.is_domain() {
                key_error(path, text, t, k, &format!("the tank and body give an invalid grid domain (`{name}` {reason})"))
            } else {
                key_error(path, text, t, k, reason)
            }
        }
        // A gauge's face covers too many of the plate's particles: its key.
        mps_core::Error::CapacityExceeded {
            what: "gauge face particles",
            capacity,
        } => key_error(
            path,
            text,
            body_table,
            "sensor_face_m",
            &format!(
                "the face covers more of the plate's bottom particles than a gauge holds ({capacity}): at most {} l0",
                capacity - 1
            ),
        ),
        mps_core::Error::CapacityExceeded { what, capacity } => HarnessError::input(format!(
            "{}:{}: [tank]/[fluid]/[{body_table}]: the layout needs more {what} than the compiled capacity {capacity}",
            path.display(),
            Spans::of(text).table_line("tank").unwrap_or(1)
        )),
        other => HarnessError::input(format!("{}: cannot build the case: {other}", path.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key a core parameter maps to is a key of a shipped case file
    /// (a renamed key or a mistyped table would otherwise send the user to
    /// a line that does not exist). The builders' parameters; those of the
    /// core's `Config` are checked by `tests/config_keys.rs`.
    #[test]
    fn every_core_parameter_maps_to_a_real_key() {
        let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../cases"));
        let mut unmapped = Vec::new();
        // The wedge's case file is not shipped yet: until it is, its keys
        // are not checked (and are checked as soon as it exists).
        let wedge = dir.join("wedge.toml").exists();
        let mut files = vec![
            ("plate", "plate"),
            ("block", "block"),
            ("dambreak", "column"),
            ("hydrostatic", "water"),
        ];
        if wedge {
            files.push(("wedge", "wedge"));
        }
        for &p in Param::ALL {
            // Each kind of file with the table of its body or water.
            let mut seen = None;
            for &(file, body) in &files {
                let text = std::fs::read_to_string(dir.join(format!("{file}.toml"))).unwrap();
                if let Some((t, k)) = core_key(p, body) {
                    let here = Spans::of(&text).key_line(t, k).is_some();
                    seen = Some(seen.unwrap_or(false) || here);
                }
            }
            let pending = !wedge && matches!(core_key(p, "wedge"), Some(("wedge", _)));
            match seen {
                Some(false) if pending => {}
                Some(false) => panic!("{p:?} (`{p}`) maps to a key that no case file has"),
                Some(true) => {}
                None => unmapped.push(p),
            }
        }
        // The parameters only the builders check (no key sets them).
        assert_eq!(unmapped.len(), 8, "{unmapped:?}");
    }
}
