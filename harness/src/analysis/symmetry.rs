//! The plate's left-right mirror asymmetry at its peak: at 0 degrees the
//! plate and the pool are symmetric about the plate's centre, so every
//! difference between mirrored particles is the scheme's.

use crate::run::plate::PlateRun;

/// Left-right mirror asymmetry of the plate at its peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Symmetry {
    /// The overall peak (Pa), the reference of the relative figures.
    pub peak: f64,
    /// Time of the peak (s).
    pub time: f64,
    /// Largest `|P_k - P_mirror(k)|` over all plate particles (Pa).
    pub max_pair: f64,
    /// Its particle pair (body indices).
    pub pair: (usize, usize),
    /// Largest difference over the bottom row only (Pa).
    pub max_bottom_pair: f64,
    /// `|gauge(-L) - gauge(+L)|` at the peak (Pa), if the gauges are mirrored.
    pub gauge_difference: Option<f64>,
    /// Bottom-row pressures at the peak, `(x along the plate (m), P)`.
    pub bottom_row: Vec<(f64, f64)>,
}

/// The mirror asymmetry at the peak: body particle `k = ky nx + kx` mirrors
/// `ky nx + (nx - 1 - kx)` (the plate at 0 degrees is symmetric about its centre).
pub fn symmetry(run: &PlateRun) -> Option<Symmetry> {
    let p = run.peak.as_ref()?;
    let (nx, ny) = (p.nx, p.ny);
    let l0 = run.case.config.kernel.l0 as f64;
    let (mut max_pair, mut pair, mut max_bottom) = (0.0f64, (0usize, nx.saturating_sub(1)), 0.0f64);
    for ky in 0..ny {
        for kx in 0..nx / 2 {
            let (a, b) = (ky * nx + kx, ky * nx + (nx - 1 - kx));
            let d = (p.body[a] as f64 - p.body[b] as f64).abs();
            if d > max_pair {
                max_pair = d;
                pair = (a, b);
            }
            if ky == 0 {
                max_bottom = max_bottom.max(d);
            }
        }
    }
    let xs: Vec<f32> = run.gauges.iter().map(|g| g.0).collect();
    let mut gauge_difference = None;
    for (i, xi) in xs.iter().enumerate() {
        if *xi < 0.0 {
            if let Some(j) = xs.iter().position(|xj| (xj + xi).abs() < 1e-7) {
                let d = (p.gauge_values[i] as f64 - p.gauge_values[j] as f64).abs();
                gauge_difference = Some(gauge_difference.map_or(d, |g: f64| g.max(d)));
            }
        }
    }
    let hx = (nx as f64 - 1.0) * 0.5;
    let bottom_row = (0..nx)
        .map(|kx| ((kx as f64 - hx) * l0, p.body[kx] as f64))
        .collect();
    Some(Symmetry {
        peak: p.pressure as f64,
        time: p.time as f64,
        max_pair,
        pair,
        max_bottom_pair: max_bottom,
        gauge_difference,
        bottom_row,
    })
}
