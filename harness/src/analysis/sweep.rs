//! The plate sweep's table and `harness collect`.
//!
//! Every plate run writes `sweep_row.json` into its case folder: a
//! [`SweepRow`], everything the sweep table needs of that case (gauge
//! peaks, the peak particle's velocity, the reference values it was
//! compared with, the wall time) and which sweep it belongs to. The table
//! (`cp_vs_angle.csv`, `cp_vs_angle.svg`, `summary.json`) is rendered from
//! rows only ([`crate::report::sweep_table::write_table`]), by `harness sweep plate` from the rows of
//! the cases it ran and by `harness collect` from the rows it reads, so
//! the two cannot differ. Floats are written so that they read back bit
//! for bit (`f32` values widened to `f64`, serde_json's `float_roundtrip`;
//! infinities as `"inf"`).

use crate::analysis::reference::Reference;
use crate::analysis::wagner_plate::PlateReference;
use crate::run::job::{shown, Outcome, PlateOutcome};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A slice of a sweep (`--shard K/N`): slice `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 1 to `count`.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl Shard {
    /// Whether the angle at position `i` (0-based) of the list belongs to
    /// this shard: position `i` goes to shard `(i mod N) + 1`.
    pub fn takes(&self, i: usize) -> bool {
        i % self.count + 1 == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The row file of a case folder.
pub const ROW_FILE: &str = "sweep_row.json";

/// The `format` of [`SweepRow`] files this harness writes and reads.
pub const ROW_FORMAT: &str = "harness sweep row 2";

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
    /// The like-for-like reference Cp of the gauge
    /// ([`crate::analysis::wagner_plate`]), None where there is none (0
    /// degrees, or a case it cannot be computed for).
    pub reference_cp: Option<f64>,
    /// Time of the reference's peak from the run's start (s).
    pub reference_t_peak_s: Option<f64>,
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
    /// The classic of the reference table at the angle: Wagner's point
    /// peak of a symmetric wedge (the table's row or the formula), printed
    /// beside the result, not compared with it.
    #[serde(with = "any_f64")]
    pub wedge_point_peak_cp: f64,
    pub table2: Option<Table2Ref>,
    /// Wall time of the case's time loop (s).
    #[serde(with = "any_f64")]
    pub wall_seconds: f64,
    /// Why the run was unhealthy (it was kept going by the case file's
    /// `allow_unhealthy`), None for a healthy run; `collect` refuses such a row.
    pub unhealthy: Option<String>,
}

impl SweepRow {
    /// The row of a finished plate run, with its like-for-like reference
    /// `like` (if there is one).
    pub fn of(
        o: &Outcome,
        p: &PlateOutcome,
        r: &Reference,
        like: Option<&PlateReference>,
        sweep: &SweepOf,
        shard: Option<Shard>,
    ) -> SweepRow {
        let a = p.run.case.angle_deg as f64;
        SweepRow {
            format: ROW_FORMAT.into(),
            case: o.name.clone(),
            angle_deg: p.run.case.angle_deg,
            sweep: sweep.clone(),
            shard,
            dynamic_pressure_pa: p.run.q,
            gauges: o
                .gauges
                .iter()
                .enumerate()
                .map(|(k, g)| {
                    let lr = like.and_then(|l| l.gauges.get(k));
                    RowGauge {
                        local_x_m: g.local_x,
                        reading_max_pa: g.reading_max,
                        reading_t_max_s: g.reading_t_max,
                        raw_max_pa: g.max,
                        raw_t_max_s: g.t_max,
                        reference_cp: lr.and_then(|l| l.cp),
                        reference_t_peak_s: lr.and_then(|l| l.t_peak),
                    }
                })
                .collect(),
            peak_particle: p.peak.map(|k| PeakVelocity {
                u_m_s: k.u,
                v_m_s: k.v,
            }),
            wedge_point_peak_cp: r.cp_at(a).cp,
            table2: r.table2_at(a).map(|t| Table2Ref {
                u_m_s: t.u,
                v_m_s: t.v,
                source: t.source.clone(),
            }),
            wall_seconds: o.wall_seconds,
            unhealthy: o.health.reason.clone(),
        }
    }

    /// Cp of each gauge, the overall Cp and its gauge ([`crate::analysis::cp::gauge_cps`]).
    pub fn cps(&self) -> (Vec<f64>, f64, usize) {
        let readings: Vec<f32> = self.gauges.iter().map(|g| g.reading_max_pa).collect();
        crate::analysis::cp::gauge_cps(&readings, self.dynamic_pressure_pa)
    }

    /// The reference Cp of gauge `g` if its peak comes within the run (the
    /// one a deviation is computed from).
    pub fn compared_reference(&self, g: usize) -> Option<f64> {
        let r = self.gauges.get(g)?;
        let reached = r.reference_t_peak_s? <= self.sweep.end_time_s;
        r.reference_cp.filter(|_| reached)
    }

    /// Cp of each gauge's raw peak.
    pub fn raw_cps(&self) -> Vec<f64> {
        self.gauges
            .iter()
            .map(|g| crate::analysis::cp::cp(g.raw_max_pa, self.dynamic_pressure_pa))
            .collect()
    }

    /// The row file's text.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".into());
        s.push('\n');
        s
    }

    /// Reads a row file's text, refusing values no run writes (a row edited
    /// or damaged by hand would otherwise give NaN or negative Cp in the
    /// table).
    pub fn from_json(text: &str) -> Result<SweepRow, String> {
        let row: SweepRow = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if row.format != ROW_FORMAT {
            return Err(format!(
                "format `{}` is not `{ROW_FORMAT}` (written by another harness version)",
                row.format
            ));
        }
        row.check()?;
        Ok(row)
    }

    /// The ranges a run's row is in: the field and the reason otherwise.
    pub fn check(&self) -> Result<(), String> {
        let bad = |field: &str, why: &str| Err(format!("{field}: {why}"));
        if !(self.dynamic_pressure_pa.is_finite() && self.dynamic_pressure_pa > 0.0) {
            return bad("dynamic_pressure_pa", "must be finite and > 0");
        }
        if !(self.angle_deg.is_finite()
            && (0.0..=crate::casefile::MAX_ANGLE_DEG).contains(&self.angle_deg))
        {
            return bad("angle_deg", "must be in [0, 45] degrees");
        }
        if !(self.wedge_point_peak_cp > 0.0) {
            return bad("wedge_point_peak_cp", "must be > 0 (or \"inf\" at 0 deg)");
        }
        if !(self.sweep.end_time_s.is_finite() && self.sweep.end_time_s > 0.0) {
            return bad("sweep.end_time_s", "must be finite and > 0");
        }
        if self.gauges.is_empty() {
            return bad("gauges", "must list the gauges");
        }
        for (k, g) in self.gauges.iter().enumerate() {
            let fin = [
                g.local_x_m,
                g.reading_max_pa,
                g.reading_t_max_s,
                g.raw_max_pa,
                g.raw_t_max_s,
            ]
            .iter()
            .all(|v| v.is_finite());
            if !fin || g.reading_t_max_s < 0.0 || g.raw_t_max_s < 0.0 {
                return bad(
                    &format!("gauges[{k}]"),
                    "positions, pressures and times must be finite, times >= 0",
                );
            }
            if let Some(r) = g.reference_cp {
                if !(r.is_finite() && r > 0.0) {
                    return bad(
                        &format!("gauges[{k}].reference_cp"),
                        "must be finite and > 0",
                    );
                }
            }
        }
        if !(self.wall_seconds.is_finite() && self.wall_seconds >= 0.0) {
            return bad("wall_seconds", "must be finite and >= 0");
        }
        Ok(())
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
                reference_cp: Some(193.01234567891234),
                reference_t_peak_s: None,
            }],
            peak_particle: Some(PeakVelocity {
                u_m_s: -0.6311245,
                v_m_s: 3.0e-45,
            }),
            wedge_point_peak_cp: f64::INFINITY,
            table2: Some(Table2Ref {
                u_m_s: -0.3241,
                v_m_s: 1.0 / 3.0,
                source: "Table 2".into(),
            }),
            wall_seconds: 1.0 / 7.0,
            unhealthy: None,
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
        assert!(r.to_json().contains("\"wedge_point_peak_cp\": \"inf\""));
    }

    /// Issue 24, point 7: values no run writes are refused with the field.
    #[test]
    fn impossible_rows_are_refused() {
        let mut r = row();
        r.dynamic_pressure_pa = 0.0;
        let e = SweepRow::from_json(&r.to_json()).unwrap_err();
        assert!(
            e.contains("dynamic_pressure_pa: must be finite and > 0"),
            "{e}"
        );
        let mut r = row();
        r.gauges[0].reference_cp = Some(-5.0);
        let e = SweepRow::from_json(&r.to_json()).unwrap_err();
        assert!(e.contains("gauges[0].reference_cp"), "{e}");
        let mut r = row();
        r.angle_deg = 90.0;
        assert!(SweepRow::from_json(&r.to_json())
            .unwrap_err()
            .contains("angle_deg"));
        let mut r = row();
        r.wedge_point_peak_cp = -5.0;
        assert!(SweepRow::from_json(&r.to_json())
            .unwrap_err()
            .contains("wedge_point_peak_cp"));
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
