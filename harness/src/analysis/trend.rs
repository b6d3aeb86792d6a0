//! Fits and trends of a study's results: the least-squares line of the
//! block's peak against its density, and the sweep's check of the paper's
//! fig. 11 trend of Cp against the incident angle.

/// Least-squares line `y = a + b x` and its `R^2`. `None` with fewer than
/// two distinct x.
pub fn linear_fit(xs: &[f64], ys: &[f64]) -> Option<(f64, f64, f64)> {
    let n = xs.len().min(ys.len());
    if n < 2 {
        return None;
    }
    let mx = xs[..n].iter().sum::<f64>() / n as f64;
    let my = ys[..n].iter().sum::<f64>() / n as f64;
    let sxx: f64 = xs[..n].iter().map(|x| (x - mx).powi(2)).sum();
    if !(sxx > 0.0) {
        return None;
    }
    let sxy: f64 = xs[..n]
        .iter()
        .zip(&ys[..n])
        .map(|(x, y)| (x - mx) * (y - my))
        .sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let ss_tot: f64 = ys[..n].iter().map(|y| (y - my).powi(2)).sum();
    let ss_res: f64 = xs[..n]
        .iter()
        .zip(&ys[..n])
        .map(|(x, y)| (y - a - b * x).powi(2))
        .sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Some((a, b, r2))
}

/// Result of the sweep's trend check.
#[derive(Debug, Clone, PartialEq)]
pub struct Trend {
    /// The angle the monotone fall is checked from (the larger of Cp(1), Cp(2)).
    pub from_angle: Option<f64>,
    /// Pairs of consecutive angles (from that one up) where Cp does not fall.
    pub rises: Vec<(f64, f64, f64, f64)>,
    /// Pairs checked.
    pub pairs: usize,
    /// Least-squares slope of Cp over the angles from `from_angle` (per degree).
    pub slope: Option<f64>,
    /// Cp(0) < Cp(1), if both were run.
    pub zero_below_one: Option<bool>,
    /// Cp(0) < Cp(2), if both were run.
    pub zero_below_two: Option<bool>,
}

fn at(points: &[(f64, f64)], a: f64) -> Option<f64> {
    points.iter().find(|p| (p.0 - a).abs() < 1e-4).map(|p| p.1)
}

/// Checks the paper's fig. 11 trend on `(angle, Cp)` points: Cp falls with
/// the angle from 1-2 degrees up, and Cp(0) is below Cp(1) and Cp(2).
pub fn trend(points: &[(f64, f64)]) -> Trend {
    let mut pts: Vec<(f64, f64)> = points.to_vec();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let c0 = at(&pts, 0.0);
    let c1 = at(&pts, 1.0);
    let c2 = at(&pts, 2.0);
    let from_angle = match (c1, c2) {
        (Some(a), Some(b)) => Some(if a >= b { 1.0 } else { 2.0 }),
        (Some(_), None) => Some(1.0),
        (None, Some(_)) => Some(2.0),
        (None, None) => pts.iter().map(|p| p.0).find(|a| *a >= 1.0),
    };
    let tail: Vec<(f64, f64)> = match from_angle {
        Some(f) => pts.iter().copied().filter(|p| p.0 >= f - 1e-4).collect(),
        None => Vec::new(),
    };
    let rises: Vec<(f64, f64, f64, f64)> = tail
        .windows(2)
        .filter(|w| !(w[1].1 < w[0].1))
        .map(|w| (w[0].0, w[1].0, w[0].1, w[1].1))
        .collect();
    let xs: Vec<f64> = tail.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = tail.iter().map(|p| p.1).collect();
    Trend {
        from_angle,
        pairs: tail.len().saturating_sub(1),
        rises,
        slope: linear_fit(&xs, &ys).map(|f| f.1),
        zero_below_one: c0.zip(c1).map(|(a, b)| a < b),
        zero_below_two: c0.zip(c2).map(|(a, b)| a < b),
    }
}
