//! The plate sweep's table and `harness collect`.
//!
//! Every plate run writes `sweep_row.json` into its case folder: a
//! [`SweepRow`], everything the sweep table needs of that case (gauge
//! peaks, the peak particle's velocity, the reference values it was
//! compared with, the wall time) and which sweep it belongs to. The table
//! (`cp_vs_angle.csv`, `cp_vs_angle.svg`, `summary.json`) is rendered from
//! rows only ([`write_table`]), by `harness sweep plate` from the rows of
//! the cases it ran and by `harness collect` from the rows it reads, so
//! the two cannot differ. Floats are written so that they read back bit
//! for bit (`f32` values widened to `f64`, serde_json's `float_roundtrip`;
//! infinities as `"inf"`).

use crate::cli::{angle_label, Cli, Shard};
use crate::error::HarnessError;
use crate::output::{prepare_parent, staged, write_file};
use crate::plot;
use crate::reference::Reference;
use crate::report::{self, pretty};
use crate::sim::{shown, Outcome, PlateOutcome};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::{Path, PathBuf};

/// The row file of a case folder.
pub const ROW_FILE: &str = "sweep_row.json";

/// The `format` of [`SweepRow`] files this harness writes and reads.
pub const ROW_FORMAT: &str = "harness sweep row 1";

/// The whole-sweep table's files in the sweep folder.
pub const TABLE_FILES: [&str; 3] = ["cp_vs_angle.csv", "cp_vs_angle.svg", "summary.json"];

/// The sweep a row belongs to.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepOf {
    /// The case file, as the run showed it.
    pub case_file: String,
    /// FNV-1a (64 bit) of the case file's text, hexadecimal.
    pub case_file_fnv1a64: String,
    /// The simulated end time (s).
    #[serde(with = "any_f64")]
    pub end_time_s: f64,
    /// The angles of the whole sweep, in the order given (one angle for a
    /// single plate run).
    #[serde(with = "wide_f32_vec")]
    pub angles_deg: Vec<f32>,
    /// The reference sources without numbers, listed under the table.
    pub not_compared: Vec<NotCompared>,
}

/// A reference source that is only a plot.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NotCompared {
    pub source: String,
    pub note: String,
}

/// One gauge of a row.
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RowGauge {
    /// Position along the plate from its centre (m).
    #[serde(with = "wide_f32")]
    pub local_x_m: f32,
    /// Largest transducer reading (Pa) and its time (s).
    #[serde(with = "wide_f32")]
    pub reading_max_pa: f32,
    #[serde(with = "wide_f32")]
    pub reading_t_max_s: f32,
    /// Largest one-particle (raw) pressure (Pa) and its time (s).
    #[serde(with = "wide_f32")]
    pub raw_max_pa: f32,
    #[serde(with = "wide_f32")]
    pub raw_t_max_s: f32,
}

/// The velocity of the fluid particle nearest the bottom centre at the peak.
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeakVelocity {
    #[serde(with = "wide_f32")]
    pub u_m_s: f32,
    #[serde(with = "wide_f32")]
    pub v_m_s: f32,
}

/// The paper's Table 2 row at the row's angle.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Table2Ref {
    #[serde(with = "any_f64")]
    pub u_m_s: f64,
    #[serde(with = "any_f64")]
    pub v_m_s: f64,
    pub source: String,
}

/// One case of the sweep table (`sweep_row.json`).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepRow {
    /// [`ROW_FORMAT`].
    pub format: String,
    /// The case name (`plate_2deg`).
    pub case: String,
    /// Incident angle (degrees).
    #[serde(with = "wide_f32")]
    pub angle_deg: f32,
    /// The sweep the case was run in.
    pub sweep: SweepOf,
    /// The shard that ran it, if the sweep was sharded.
    pub shard: Option<Shard>,
    /// `0.5 rho U^2` (Pa).
    #[serde(with = "any_f64")]
    pub dynamic_pressure_pa: f64,
    pub gauges: Vec<RowGauge>,
    /// None when no pressure rose on the gauges.
    pub peak_particle: Option<PeakVelocity>,
    /// The reference Cp at the angle (the table's row or Wagner's formula).
    #[serde(with = "any_f64")]
    pub reference_cp: f64,
    pub table2: Option<Table2Ref>,
    /// Wall time of the case's time loop (s).
    #[serde(with = "any_f64")]
    pub wall_seconds: f64,
}

impl SweepRow {
    /// The row of a finished plate run.
    pub fn of(
        o: &Outcome,
        p: &PlateOutcome,
        r: &Reference,
        sweep: &SweepOf,
        shard: Option<Shard>,
    ) -> SweepRow {
        let a = p.case.angle_deg as f64;
        SweepRow {
            format: ROW_FORMAT.into(),
            case: o.name.clone(),
            angle_deg: p.case.angle_deg,
            sweep: sweep.clone(),
            shard,
            dynamic_pressure_pa: report::dynamic_pressure(p),
            gauges: o
                .gauges
                .iter()
                .map(|g| RowGauge {
                    local_x_m: g.local_x,
                    reading_max_pa: g.reading_max,
                    reading_t_max_s: g.reading_t_max,
                    raw_max_pa: g.max,
                    raw_t_max_s: g.t_max,
                })
                .collect(),
            peak_particle: p.peak.map(|k| PeakVelocity {
                u_m_s: k.u,
                v_m_s: k.v,
            }),
            reference_cp: r.cp_at(a).cp,
            table2: r.table2_at(a).map(|t| Table2Ref {
                u_m_s: t.u,
                v_m_s: t.v,
                source: t.source.clone(),
            }),
            wall_seconds: o.wall_seconds,
        }
    }

    /// Cp of each gauge, the overall Cp and its gauge ([`report::gauge_cps`]).
    pub fn cps(&self) -> (Vec<f64>, f64, usize) {
        let readings: Vec<f32> = self.gauges.iter().map(|g| g.reading_max_pa).collect();
        report::gauge_cps(&readings, self.dynamic_pressure_pa)
    }

    /// Cp of each gauge's raw peak.
    pub fn raw_cps(&self) -> Vec<f64> {
        self.gauges
            .iter()
            .map(|g| report::cp(g.raw_max_pa, self.dynamic_pressure_pa))
            .collect()
    }

    /// The row file's text.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".into());
        s.push('\n');
        s
    }

    /// Reads a row file's text.
    pub fn from_json(text: &str) -> Result<SweepRow, String> {
        let row: SweepRow = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if row.format != ROW_FORMAT {
            return Err(format!(
                "format `{}` is not `{ROW_FORMAT}` (written by another harness version)",
                row.format
            ));
        }
        Ok(row)
    }
}

/// The [`SweepOf`] of a run of `angles` from the case file `path` (text
/// `text`) to `end_time_s`.
pub fn sweep_of(
    path: &Path,
    text: &str,
    end_time_s: f64,
    angles: &[f32],
    r: &Reference,
) -> SweepOf {
    SweepOf {
        case_file: shown(path),
        case_file_fnv1a64: format!("{:016x}", fnv1a64(text.as_bytes())),
        end_time_s,
        angles_deg: angles.to_vec(),
        not_compared: r
            .plot_only
            .iter()
            .map(|p| NotCompared {
                source: p.source.clone(),
                note: p.note.clone(),
            })
            .collect(),
    }
}

/// FNV-1a, 64 bit.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Sorts rows by angle, the table's order.
pub fn sort_rows(rows: &mut [SweepRow]) {
    rows.sort_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg));
}

/// Writes the sweep table of `rows` (sorted, not empty, all with the same
/// gauges) into `dir`, naming the files as in `shown_dir` (where `dir`
/// ends up: [`write_table`] may write into a staging folder). Returns the
/// text to print: the table and the list of outputs.
pub fn write_table(
    dir: &Path,
    shown_dir: &Path,
    rows: &[SweepRow],
) -> Result<String, HarnessError> {
    let first = rows
        .first()
        .ok_or_else(|| HarnessError::runtime("the sweep table needs at least one row"))?;
    let [csv_name, svg_name, summary_name] = TABLE_FILES;
    let (text, j) = report::sweep_report(rows);
    write_file(&dir.join(csv_name), report::sweep_csv(rows).as_bytes())?;
    let overall: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.angle_deg as f64, r.cps().1))
        .collect();
    let per_gauge: Vec<(String, Vec<(f64, f64)>)> = first
        .gauges
        .iter()
        .enumerate()
        .map(|(g, gauge)| {
            let x = gauge.local_x_m;
            (
                format!("MPS gauge {g} (x = {x:+.3} m)"),
                rows.iter()
                    .map(|r| (r.angle_deg as f64, r.cps().0[g]))
                    .collect(),
            )
        })
        .collect();
    let svg = plot::cp_vs_angle(&overall, &per_gauge, report::wagner)?;
    write_file(&dir.join(svg_name), svg.as_bytes())?;
    let (csv_path, svg_path, summary_path) = (
        shown_dir.join(csv_name),
        shown_dir.join(svg_name),
        shown_dir.join(summary_name),
    );
    let summary = json!({"sweep": "plate", "case_file": first.sweep.case_file, "result": j,
        "outputs": {"cp_vs_angle_csv": shown(&csv_path), "cp_vs_angle_svg": shown(&svg_path)}});
    write_file(&dir.join(summary_name), pretty(&summary).as_bytes())?;
    Ok(format!(
        "{}\n  outputs: {}, {}, {}",
        text.trim_end(),
        shown(&csv_path),
        shown(&svg_path),
        shown(&summary_path)
    ))
}

/// Removes a whole-sweep table that an earlier run left in `root` (a
/// shard's folder: the table no longer describes its cases). Returns the
/// files removed. `summary.json` goes only when it is a sweep's.
pub fn remove_stale_table(root: &Path) -> Result<Vec<PathBuf>, HarnessError> {
    let mut removed = Vec::new();
    for name in TABLE_FILES {
        let p = root.join(name);
        if !p.is_file() {
            continue;
        }
        if name == "summary.json" {
            let is_sweep = std::fs::read_to_string(&p)
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .is_some_and(|v| v.get("sweep").is_some());
            if !is_sweep {
                continue;
            }
        }
        std::fs::remove_file(&p).map_err(|e| {
            HarnessError::runtime(format!(
                "{}: cannot remove the earlier sweep table: {e}",
                p.display()
            ))
        })?;
        removed.push(p);
    }
    Ok(removed)
}

/// The case folders of a sweep folder: its sub-folders but hidden ones and
/// staging leftovers (`NAME.partial`, `NAME.old`), sorted.
fn case_folders(dir: &Path) -> Result<Vec<PathBuf>, HarnessError> {
    let rd = std::fs::read_dir(dir).map_err(|e| {
        HarnessError::input(format!("collect: {}: cannot read: {e}", dir.display()))
    })?;
    let mut subs: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .filter(|p| {
            let n = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            !n.starts_with('.') && !n.ends_with(".partial") && !n.ends_with(".old")
        })
        .collect();
    subs.sort();
    Ok(subs)
}

/// `p` made absolute with its symbolic links resolved, as far as it exists
/// (the rest appended as given).
fn resolved(p: &Path) -> PathBuf {
    let mut rest = Vec::new();
    let mut cur = p.to_path_buf();
    loop {
        if let Ok(c) = cur.canonicalize() {
            return rest.iter().rev().fold(c, |acc: PathBuf, n| acc.join(n));
        }
        match (cur.parent(), cur.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                cur = if parent.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    parent.to_path_buf()
                };
            }
            _ => return p.to_path_buf(),
        }
    }
}

/// `harness collect DIR...`.
pub fn collect_command(cli: &Cli, dirs: &[PathBuf]) -> Result<(), HarnessError> {
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join("collect"));
    // 1. The folders exist and none overlaps the output folder.
    let out_abs = resolved(&out);
    for d in dirs {
        if !d.exists() {
            return Err(HarnessError::input(format!(
                "collect: {}: no such directory",
                d.display()
            )));
        }
        if !d.is_dir() {
            return Err(HarnessError::input(format!(
                "collect: {}: not a directory",
                d.display()
            )));
        }
        let d_abs = resolved(d);
        if d_abs.starts_with(&out_abs) || out_abs.starts_with(&d_abs) {
            return Err(HarnessError::input(format!(
                "collect: --out {}: overlaps the input folder {} (collect replaces its output folder whole); choose another --out",
                out.display(),
                d.display()
            )));
        }
        if d.join(ROW_FILE).is_file() {
            return Err(HarnessError::input(format!(
                "collect: {}: is a case folder (it holds {ROW_FILE}); give the sweep folder that holds the case folders",
                d.display()
            )));
        }
    }
    // 2. Every case folder's row.
    let mut rows: Vec<(SweepRow, PathBuf)> = Vec::new();
    for d in dirs {
        let subs = case_folders(d)?;
        if subs.is_empty() {
            return Err(HarnessError::input(format!(
                "collect: {}: holds no case folder (a sweep's --out folder has one sub-folder per case, each with {ROW_FILE})",
                d.display()
            )));
        }
        for s in subs {
            let f = s.join(ROW_FILE);
            let text = match std::fs::read_to_string(&f) {
                Ok(t) => t,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Err(HarnessError::input(format!(
                        "collect: {}: missing: {} is not the case folder of a plate run (or was written by a harness without row files; run the case again)",
                        f.display(),
                        s.display()
                    )))
                }
                Err(e) => {
                    return Err(HarnessError::input(format!(
                        "collect: {}: cannot read: {e}",
                        f.display()
                    )))
                }
            };
            let row = SweepRow::from_json(&text).map_err(|e| {
                HarnessError::input(format!("collect: {}: malformed row file: {e}", f.display()))
            })?;
            rows.push((row, f));
        }
    }
    // 3. No angle twice; one sweep setup; every angle of the sweeps there.
    for (k, (r, f)) in rows.iter().enumerate() {
        if let Some((_, g)) = rows[..k]
            .iter()
            .find(|(q, _)| (q.angle_deg - r.angle_deg).abs() < 1e-6)
        {
            return Err(HarnessError::input(format!(
                "collect: angle {} deg is given twice: {} and {}",
                angle_label(r.angle_deg),
                g.display(),
                f.display()
            )));
        }
    }
    let (first, first_file) = &rows[0];
    for (r, f) in &rows[1..] {
        let differs = |what: &str, a: String, b: String| {
            HarnessError::input(format!(
                "collect: {}: not from the same sweep setup as {}: {what} differs ({b} against {a})",
                f.display(),
                first_file.display()
            ))
        };
        let (s0, s) = (&first.sweep, &r.sweep);
        if s.case_file_fnv1a64 != s0.case_file_fnv1a64 {
            return Err(differs(
                "the case file",
                format!("{} with FNV-1a {}", s0.case_file, s0.case_file_fnv1a64),
                format!("{} with FNV-1a {}", s.case_file, s.case_file_fnv1a64),
            ));
        }
        if s.end_time_s.to_bits() != s0.end_time_s.to_bits() {
            return Err(differs(
                "the end time",
                format!("{} s", s0.end_time_s),
                format!("{} s", s.end_time_s),
            ));
        }
        if s.not_compared != s0.not_compared {
            return Err(differs(
                "the reference table's plot-only sources",
                format!("{:?}", s0.not_compared),
                format!("{:?}", s.not_compared),
            ));
        }
        if r.gauges.len() != first.gauges.len() {
            return Err(differs(
                "the number of gauges",
                first.gauges.len().to_string(),
                r.gauges.len().to_string(),
            ));
        }
    }
    for (r, f) in &rows {
        for (i, a) in r.sweep.angles_deg.iter().enumerate() {
            if !rows.iter().any(|(q, _)| (q.angle_deg - a).abs() < 1e-6) {
                let which = match r.shard {
                    Some(s) => format!("shard {}/{} of that sweep", i % s.count + 1, s.count),
                    None => "that sweep's folder".into(),
                };
                return Err(HarnessError::input(format!(
                    "collect: angle {} deg of the sweep of {} ({} angles) is in none of the folders; collect {which} too",
                    angle_label(*a),
                    f.display(),
                    r.sweep.angles_deg.len()
                )));
            }
        }
    }
    let mut rows: Vec<SweepRow> = rows.into_iter().map(|(r, _)| r).collect();
    sort_rows(&mut rows);
    // 4. Write the table, whole or not at all.
    prepare_parent(&out)?;
    let text = staged(&out, |stage| write_table(stage, &out, &rows))?;
    say!(
        "harness: collected {} case(s) from {}",
        rows.len(),
        dirs.iter().map(|d| shown(d)).collect::<Vec<_>>().join(", ")
    );
    say!("\n{text}");
    Ok(())
}

/// (De)serialises an `f64` as a JSON number, or `"inf"`, `"-inf"`,
/// `"nan"` for what JSON cannot hold.
mod any_f64 {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else if v.is_nan() {
            s.serialize_str("nan")
        } else if *v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    struct V;

    impl Visitor<'_> for V {
        type Value = f64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a number or \"inf\", \"-inf\", \"nan\"")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
            match v {
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                "nan" => Ok(f64::NAN),
                _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
            }
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        d.deserialize_any(V)
    }
}

/// (De)serialises an `f32` as its exact `f64` value (so that it reads back
/// bit for bit); reading refuses a number that is no `f32`.
mod wide_f32 {
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f32, s: S) -> Result<S::Ok, S::Error> {
        super::any_f64::serialize(&(*v as f64), s)
    }

    pub fn from_f64<E: serde::de::Error>(x: f64) -> Result<f32, E> {
        let y = x as f32;
        if y as f64 == x || x.is_nan() {
            Ok(y)
        } else {
            Err(E::custom(format!("{x} is not an f32 value")))
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
        let x = super::any_f64::deserialize(d)?;
        from_f64(x)
    }
}

/// [`wide_f32`] for a list.
mod wide_f32_vec {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct W(#[serde(with = "super::wide_f32")] f32);

    pub fn serialize<S: Serializer>(v: &[f32], s: S) -> Result<S::Ok, S::Error> {
        v.iter().map(|x| W(*x)).collect::<Vec<W>>().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        Ok(Vec::<W>::deserialize(d)?.into_iter().map(|w| w.0).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row() -> SweepRow {
        SweepRow {
            format: ROW_FORMAT.into(),
            case: "plate_2deg".into(),
            angle_deg: 2.5,
            sweep: SweepOf {
                case_file: "cases/plate.toml".into(),
                case_file_fnv1a64: format!("{:016x}", fnv1a64(b"x")),
                end_time_s: 0.002,
                angles_deg: vec![0.0, 2.5, 0.1],
                not_compared: vec![NotCompared {
                    source: "a, \"b\"".into(),
                    note: "n".into(),
                }],
            },
            shard: Some(Shard { index: 2, count: 3 }),
            dynamic_pressure_pa: 0.5 * 1000.0 * (0.786f32 as f64).powi(2),
            gauges: vec![RowGauge {
                local_x_m: -0.02,
                reading_max_pa: 48630.117,
                reading_t_max_s: 0.0013358782,
                raw_max_pa: 1.0e-38,
                raw_t_max_s: f32::MAX,
            }],
            peak_particle: Some(PeakVelocity {
                u_m_s: -0.6311245,
                v_m_s: 3.0e-45,
            }),
            reference_cp: f64::INFINITY,
            table2: Some(Table2Ref {
                u_m_s: -0.3241,
                v_m_s: 1.0 / 3.0,
                source: "Table 2".into(),
            }),
            wall_seconds: 1.0 / 7.0,
        }
    }

    #[test]
    fn a_row_reads_back_bit_for_bit() {
        let r = row();
        let back = SweepRow::from_json(&r.to_json()).unwrap();
        assert_eq!(back, r);
        assert_eq!(
            back.dynamic_pressure_pa.to_bits(),
            r.dynamic_pressure_pa.to_bits()
        );
        // Awkward f64s: 17 significant digits, subnormal, large.
        for x in [
            0.1 + 0.2,
            157.43090631173882,
            2.2250738585072014e-308,
            5e-324,
            1.7976931348623157e308,
            -0.0,
        ] {
            let mut r2 = r.clone();
            r2.wall_seconds = x;
            let b = SweepRow::from_json(&r2.to_json()).unwrap();
            assert_eq!(b.wall_seconds.to_bits(), x.to_bits(), "{x:e}");
        }
        assert!(r.to_json().contains("\"reference_cp\": \"inf\""));
    }

    #[test]
    fn a_bad_row_is_refused_with_the_reason() {
        let text = row().to_json();
        let e = SweepRow::from_json(&text.replace("\"case\":", "\"kase\":")).unwrap_err();
        assert!(e.contains("unknown field `kase`"), "{e}");
        let e = SweepRow::from_json(&text.replace("\"angle_deg\": 2.5", "\"angle_deg\": 0.1"))
            .unwrap_err();
        assert!(e.contains("0.1 is not an f32 value"), "{e}");
        let e = SweepRow::from_json(&text.replace(ROW_FORMAT, "other 9")).unwrap_err();
        assert!(e.contains("format `other 9`"), "{e}");
        assert!(SweepRow::from_json(&text[..text.len() / 2]).is_err());
    }

    #[test]
    fn fnv1a64_of_known_strings() {
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }
}
