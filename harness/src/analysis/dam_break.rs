//! The dam break's surge front against Martin & Moyce (1952): their data
//! read from `cases/reference/`, the deviation of a simulated front
//! `Z(T)` from it, and the start delay that fits it best.

use crate::analysis::reference::split_csv;
use crate::error::HarnessError;
use std::path::Path;

/// Largest gate delay of the data fitted in the dam-break section (in T):
/// 0.5 is 27 ms for the 2.25 in column, above any hand-lifted gate's
/// opening time that would still let the data be called a dam break.
pub const DAM_BREAK_MAX_DELAY: f64 = 0.5;

/// Linear interpolation of `series` (sorted by x) at `x`; `None` outside it.
pub fn interpolate(series: &[(f64, f64)], x: f64) -> Option<f64> {
    let k = series.partition_point(|p| p.0 < x);
    if k == 0 {
        return series.first().filter(|p| p.0 == x).map(|p| p.1);
    }
    let (a, b) = (series[k - 1], *series.get(k)?);
    if b.0 == a.0 {
        return Some(b.1);
    }
    Some(a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
}

/// The simulated front against the data.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontDeviation {
    /// `(T, Z data, Z simulated)` of the data points used.
    pub points: Vec<(f64, f64, f64)>,
    /// RMS of `(Z_sim - Z_data) / Z_data` (%).
    pub rms_relative_percent: f64,
    /// RMS of `Z_sim - Z_data`.
    pub rms_absolute: f64,
    /// Mean of `(Z_sim - Z_data) / Z_data` (%): the bias.
    pub mean_relative_percent: f64,
}

/// The RMS deviation over the data points with `T <= t_max` that the
/// simulated series covers; `None` if there is none.
pub fn front_deviation(
    sim: &[(f64, f64)],
    data: &[(f64, f64)],
    t_max: f64,
) -> Option<FrontDeviation> {
    let points: Vec<(f64, f64, f64)> = data
        .iter()
        .filter(|d| d.0 <= t_max)
        .filter_map(|&(t, z)| interpolate(sim, t).map(|zs| (t, z, zs)))
        .collect();
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let rel2 = points
        .iter()
        .map(|p| ((p.2 - p.1) / p.1).powi(2))
        .sum::<f64>()
        / n;
    let abs2 = points.iter().map(|p| (p.2 - p.1).powi(2)).sum::<f64>() / n;
    let mean = points.iter().map(|p| (p.2 - p.1) / p.1).sum::<f64>() / n;
    Some(FrontDeviation {
        points,
        rms_relative_percent: 100.0 * rel2.sqrt(),
        rms_absolute: abs2.sqrt(),
        mean_relative_percent: 100.0 * mean,
    })
}

/// The delay of the data that fits the simulated front best: the `delta`
/// in `[0, max_delta]` (steps of 0.001) whose [`front_deviation`] of
/// `Z_sim(T - delta)` against `Z_data(T)` has the smallest RMS, with that
/// deviation. A gate lifted by hand releases the column over a finite
/// time, so an experiment's front starts late by a constant `delta`
/// (Martin & Moyce 1952 give no gate time); a front that is right but for
/// such a delay fits to within a few per cent once shifted.
pub fn front_delay(
    sim: &[(f64, f64)],
    data: &[(f64, f64)],
    t_max: f64,
    max_delta: f64,
) -> Option<(f64, FrontDeviation)> {
    let steps = (max_delta / 0.001).round() as i64;
    let compared = data.iter().filter(|p| p.0 <= t_max).count();
    let mut best: Option<(f64, FrontDeviation)> = None;
    for k in 0..=steps {
        let delta = k as f64 * 0.001;
        let shifted: Vec<(f64, f64)> = sim.iter().map(|&(t, z)| (t + delta, z)).collect();
        // Data points before the shifted series starts are not compared.
        let Some(d) = front_deviation(&shifted, data, t_max) else {
            continue;
        };
        if d.points.len() < compared {
            continue;
        }
        if best
            .as_ref()
            .is_none_or(|b| d.rms_relative_percent < b.1.rms_relative_percent)
        {
            best = Some((delta, d));
        }
    }
    best
}

/// Reads `cases/reference/dambreak_martin_moyce.csv`: `(T, Z)` rows after
/// `#` comments and the header `T,Z,source`.
pub fn load_martin_moyce(reference_dir: &Path) -> Result<Vec<(f64, f64)>, HarnessError> {
    let path = reference_dir.join("dambreak_martin_moyce.csv");
    let text =
        crate::output::read_regular_text(&path, crate::output::CASE_FILE_LIMIT).map_err(|e| {
            HarnessError::input(format!(
                "{}: cannot read the dam-break data: {e}",
                path.display()
            ))
        })?;
    let mut out = Vec::new();
    let mut header = false;
    for (k, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let f = split_csv(l)
            .map_err(|e| HarnessError::input(format!("{}:{}: {e}", path.display(), k + 1)))?;
        if !header {
            if f.len() < 2 || f[0] != "T" || f[1] != "Z" {
                return Err(HarnessError::input(format!(
                    "{}:{}: expected the header `T,Z,source`",
                    path.display(),
                    k + 1
                )));
            }
            header = true;
            continue;
        }
        let num = |i: usize, what: &str| -> Result<f64, HarnessError> {
            f.get(i)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    HarnessError::input(format!(
                        "{}:{}: {what} is not a number",
                        path.display(),
                        k + 1
                    ))
                })
        };
        out.push((num(0, "T")?, num(1, "Z")?));
    }
    if out.is_empty() {
        return Err(HarnessError::input(format!(
            "{}: no data rows",
            path.display()
        )));
    }
    if out.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err(HarnessError::input(format!(
            "{}: T must increase from row to row",
            path.display()
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_deviation() {
        let s = [(0.0, 1.0), (1.0, 2.0), (2.0, 4.0)];
        assert_eq!(interpolate(&s, 0.5), Some(1.5));
        assert_eq!(interpolate(&s, 1.5), Some(3.0));
        assert_eq!(interpolate(&s, 0.0), Some(1.0));
        assert_eq!(interpolate(&s, 2.5), None);
        assert_eq!(interpolate(&s, -0.1), None);
        // Simulation 10 % above the data at both points.
        let data = [(0.5, 1.5 / 1.1), (1.5, 3.0 / 1.1), (3.0, 9.0)];
        let d = front_deviation(&s, &data, 2.0).unwrap();
        assert_eq!(d.points.len(), 2);
        assert!((d.rms_relative_percent - 10.0).abs() < 1e-9, "{d:?}");
        assert!((d.mean_relative_percent - 10.0).abs() < 1e-9);
        let abs = (((1.5 - 1.5 / 1.1f64).powi(2) + (3.0 - 3.0 / 1.1f64).powi(2)) / 2.0).sqrt();
        assert!((d.rms_absolute - abs).abs() < 1e-12);
        assert!(front_deviation(&s, &data[2..], 10.0).is_none());
    }

    #[test]
    fn front_delay_recovers_a_late_start() {
        // Data that is the simulated front Z = 1 + T^2 started 0.25 late.
        let sim: Vec<(f64, f64)> = (0..400)
            .map(|k| k as f64 * 0.01)
            .map(|t| (t, 1.0 + t * t))
            .collect();
        let data: Vec<(f64, f64)> = [0.8, 1.2, 2.0, 2.5]
            .iter()
            .map(|&t: &f64| (t, 1.0 + (t - 0.25f64).powi(2)))
            .collect();
        let plain = front_deviation(&sim, &data, 3.0).unwrap();
        assert!(plain.rms_relative_percent > 20.0, "{plain:?}");
        let (delta, d) = front_delay(&sim, &data, 3.0, 0.5).unwrap();
        assert!((delta - 0.25).abs() < 0.0015, "delay {delta}");
        assert!(d.rms_relative_percent < 0.1, "{d:?}");
        // A delay range that cannot reach it finds the end of the range.
        let (short, _) = front_delay(&sim, &data, 3.0, 0.1).unwrap();
        assert!((short - 0.1).abs() < 1e-12);
    }
}
