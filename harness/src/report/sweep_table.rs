//! The plate sweep's table (`cp_vs_angle.csv`, `cp_vs_angle.svg`,
//! `summary.json`), rendered from [`SweepRow`]s only: `harness sweep plate`
//! from the rows of the cases it ran, `harness collect` from the rows it
//! reads, so that the two cannot differ.

use crate::analysis::cp::deviation_percent;
use crate::analysis::sweep::{SweepRow, TABLE_FILES};
use crate::analysis::trend::trend;
use crate::analysis::wagner_plate::REFERENCE_NAME;
use crate::error::HarnessError;
use crate::output::plot;
use crate::output::{display_path, write_file};
use crate::report::{num, pretty, ref_cp_text};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The sweep's table, trend check and JSON, from its rows (in the order
/// given; the sweep and `collect` sort them by angle).
pub fn sweep_report(runs: &[SweepRow]) -> (String, Value) {
    let mut t = String::new();
    let q = runs.first().map(|r| r.dynamic_pressure_pa).unwrap_or(0.0);
    let _ = writeln!(
        t,
        "plate sweep: Cp = P_max / (0.5 rho U^2) against incident angle (0.5 rho U^2 = {q:.3} Pa)"
    );
    let _ = writeln!(
        t,
        "  Cp: largest transducer reading of each gauge; ref: {REFERENCE_NAME}; deviation of the largest Cp from its gauge's ref; wedge Cp: Wagner's (1932) point peak of a symmetric wedge, the classic, not comparable with a transducer"
    );
    let ng = runs.first().map(|r| r.gauges.len()).unwrap_or(0);
    let mut head = format!("  {:>11}", "alpha (deg)");
    for g in 0..ng {
        head.push_str(&format!(
            " {:>9} {:>8}",
            format!("Cp g{g}"),
            format!("ref g{g}")
        ));
    }
    head.push_str(&format!(
        " {:>9} {:>10} {:>10} {:>10} {:>9} {:>9} {:>18} {:>8}",
        "Cp (max)",
        "deviation",
        "t_peak (s)",
        "wedge Cp",
        "u (m/s)",
        "v (m/s)",
        "Table 2 u, v",
        "raw Cp"
    ));
    let _ = writeln!(t, "{head}");
    let mut points = Vec::new();
    let mut rows = Vec::new();
    let opt = |v: Option<f64>, w: usize| match v {
        Some(v) => format!("{v:>w$.2}"),
        None => format!("{:>w$}", "n/a"),
    };
    for row in runs {
        let (cps, cp_all, best) = row.cps();
        let a = row.angle_deg as f64;
        let refs: Vec<Option<f64>> = row.gauges.iter().map(|g| g.reference_cp).collect();
        let d = row
            .compared_reference(best)
            .and_then(|r| deviation_percent(cp_all, r));
        let mut line = format!("  {:>11}", row.angle_deg);
        for (c, r) in cps.iter().zip(&refs) {
            line.push_str(&format!(" {c:>9.3} {}", opt(*r, 8)));
        }
        let (u, v) = row
            .peak_particle
            .map(|k| (format!("{:.4}", k.u_m_s), format!("{:.4}", k.v_m_s)))
            .unwrap_or(("-".into(), "-".into()));
        let t2 = row
            .table2
            .as_ref()
            .map(|t2| format!("{:.4}, {:.4}", t2.u_m_s, t2.v_m_s))
            .unwrap_or_else(|| "-".into());
        let raw_max = row.raw_cps().into_iter().fold(0.0f64, f64::max);
        line.push_str(&format!(
            " {:>9.3} {:>10} {:>10.5} {:>10} {:>9} {:>9} {:>18} {:>8.1}",
            cp_all,
            d.map(|d| format!("{d:+.1}%"))
                .unwrap_or_else(|| "n/a".into()),
            row.gauges
                .get(best)
                .map(|g| g.reading_t_max_s)
                .unwrap_or(0.0),
            ref_cp_text(row.wedge_point_peak_cp),
            u,
            v,
            t2,
            raw_max
        ));
        let _ = writeln!(t, "{line}");
        points.push((a, cp_all));
        rows.push(json!({
            "angle_deg": row.angle_deg, "case": row.case, "cp_gauges": cps, "cp": cp_all, "gauge": best,
            "reference_cp_gauges": refs,
            "deviation_percent_gauges": cps.iter().enumerate().map(|(g, c)| row.compared_reference(g).and_then(|r| deviation_percent(*c, r))).collect::<Vec<_>>(),
            "t_peak_s": row.gauges.get(best).map(|g| g.raw_t_max_s), "wedge_point_peak_cp": num(row.wedge_point_peak_cp),
            "deviation_percent": d, "peak_particle_u_m_s": row.peak_particle.map(|k| k.u_m_s), "peak_particle_v_m_s": row.peak_particle.map(|k| k.v_m_s),
            "table2": row.table2.as_ref().map(|t2| json!({"u_m_s": t2.u_m_s, "v_m_s": t2.v_m_s, "source": t2.source})),
            "wall_seconds": row.wall_seconds,
        }));
    }
    let tr = trend(&points);
    let _ = writeln!(t, "  trend check (paper fig. 11: Cp falls as alpha grows from 1-2 degrees; Cp(0) below Cp(1) and Cp(2)):");
    match tr.from_angle {
        Some(f) if tr.pairs > 0 => {
            if tr.rises.is_empty() {
                let _ = writeln!(
                    t,
                    "    Cp falls at every step from {f} deg (the larger of Cp(1), Cp(2)) up: HOLDS ({} pairs)",
                    tr.pairs
                );
            } else {
                let list: Vec<String> = tr
                    .rises
                    .iter()
                    .map(|(a, b, ca, cb)| format!("{a}->{b} deg: {ca:.3} -> {cb:.3}"))
                    .collect();
                let _ = writeln!(
                    t,
                    "    Cp falls at every step from {f} deg up: DOES NOT HOLD at {} of {} steps ({})",
                    tr.rises.len(),
                    tr.pairs,
                    list.join("; ")
                );
            }
            if let Some(s) = tr.slope {
                let _ = writeln!(
                    t,
                    "    least-squares slope of Cp from {f} deg up: {s:+.4} per degree ({})",
                    if s < 0.0 {
                        "falls on the whole"
                    } else {
                        "does not fall on the whole"
                    }
                );
            }
        }
        _ => {
            let _ = writeln!(
                t,
                "    not enough angles of 1 degree or more to check the fall"
            );
        }
    }
    let yn = |b: Option<bool>| match b {
        Some(true) => "yes",
        Some(false) => "NO",
        None => "not run",
    };
    let _ = writeln!(
        t,
        "    Cp(0) < Cp(1): {}; Cp(0) < Cp(2): {}",
        yn(tr.zero_below_one),
        yn(tr.zero_below_two)
    );
    let not_compared = runs
        .first()
        .map(|r| r.sweep.not_compared.as_slice())
        .unwrap_or(&[]);
    for po in not_compared {
        let _ = writeln!(t, "  not compared: {} ({})", po.source, po.note);
    }
    let j = json!({
        "dynamic_pressure_pa": q,
        "rows": rows,
        "trend": {
            "from_angle_deg": tr.from_angle, "pairs": tr.pairs, "holds": tr.pairs > 0 && tr.rises.is_empty(),
            "rises": tr.rises.iter().map(|(a, b, ca, cb)| json!({"from_deg": a, "to_deg": b, "cp_from": ca, "cp_to": cb})).collect::<Vec<_>>(),
            "slope_per_deg": tr.slope, "cp0_below_cp1": tr.zero_below_one, "cp0_below_cp2": tr.zero_below_two,
        },
    });
    (t, j)
}

/// `(angle, Cp)` points of the sweep's CSV and plot, from its rows.
pub fn sweep_csv(runs: &[SweepRow]) -> String {
    let ng = runs.first().map(|r| r.gauges.len()).unwrap_or(0);
    let mut o = String::from("angle_deg");
    for g in 0..ng {
        let _ = write!(o, ",cp_gauge{g},reference_cp_gauge{g}");
    }
    o.push_str(
        ",cp_max,deviation_percent,t_peak_s,peak_u_m_s,peak_v_m_s,wedge_point_peak_cp,raw_cp_max\n",
    );
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for row in runs {
        let (cps, cp_all, best) = row.cps();
        let _ = write!(o, "{}", row.angle_deg);
        for (c, g) in cps.iter().zip(&row.gauges) {
            let _ = write!(o, ",{c},{}", opt(g.reference_cp));
        }
        let (u, v) = row
            .peak_particle
            .map(|k| (k.u_m_s.to_string(), k.v_m_s.to_string()))
            .unwrap_or_default();
        let w = row.wedge_point_peak_cp;
        let d = row
            .compared_reference(best)
            .and_then(|r| deviation_percent(cp_all, r));
        let raw_max = row.raw_cps().into_iter().fold(0.0f64, f64::max);
        let _ = writeln!(
            o,
            ",{cp_all},{},{},{u},{v},{},{raw_max}",
            opt(d),
            row.gauges
                .get(best)
                .map(|g| g.reading_t_max_s)
                .unwrap_or(0.0),
            if w.is_finite() {
                w.to_string()
            } else {
                "inf".into()
            }
        );
    }
    o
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
    let (text, j) = sweep_report(rows);
    write_file(&dir.join(csv_name), sweep_csv(rows).as_bytes())?;
    let overall: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.angle_deg as f64, r.cps().1))
        .collect();
    let per_gauge = gauge_curves(
        first,
        rows,
        |g, x| format!("MPS gauge {g} (x = {x:+.3} m)"),
        |r, g| Some(r.cps().0[g]),
    );
    let references = gauge_curves(
        first,
        rows,
        |g, x| format!("reference, gauge {g} (x = {x:+.3} m)"),
        |r, g| r.gauges.get(g)?.reference_cp,
    );
    let svg = plot::cp_vs_angle(
        &overall,
        &per_gauge,
        &references,
        crate::analysis::reference::wagner_cp,
    )?;
    write_file(&dir.join(svg_name), svg.as_bytes())?;
    let (csv_path, svg_path, summary_path) = (
        shown_dir.join(csv_name),
        shown_dir.join(svg_name),
        shown_dir.join(summary_name),
    );
    let summary = json!({"sweep": "plate", "case_file": first.sweep.case_file, "result": j,
        "outputs": {"cp_vs_angle_csv": display_path(&csv_path), "cp_vs_angle_svg": display_path(&svg_path)}});
    write_file(&dir.join(summary_name), pretty(&summary).as_bytes())?;
    Ok(format!(
        "{}\n  outputs: {}, {}, {}",
        text.trim_end(),
        display_path(&csv_path),
        display_path(&svg_path),
        display_path(&summary_path)
    ))
}

/// One curve per gauge of `first`, named `label(gauge, x)`: `(angle,
/// value(row, gauge))` over the rows that have a value.
fn gauge_curves(
    first: &SweepRow,
    rows: &[SweepRow],
    label: impl Fn(usize, f32) -> String,
    value: impl Fn(&SweepRow, usize) -> Option<f64>,
) -> Vec<(String, Vec<(f64, f64)>)> {
    first
        .gauges
        .iter()
        .enumerate()
        .map(|(g, gauge)| {
            let points = rows
                .iter()
                .filter_map(|r| Some((r.angle_deg as f64, value(r, g)?)))
                .collect();
            (label(g, gauge.local_x_m), points)
        })
        .collect()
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
