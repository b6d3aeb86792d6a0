//! The pressure coefficient of the plate cases: `Cp = P_max / (0.5 rho U^2)`
//! per gauge (the transducer reading's peak, and the raw one-particle peak),
//! and the relative deviation from a reference.

use crate::run::plate::PlateRun;

/// `Cp = P_max / (0.5 rho U^2)`.
pub fn cp(p_max: f32, q: f64) -> f64 {
    p_max as f64 / q
}

/// Relative deviation in percent, or `None` when the reference is not a
/// finite non-zero number.
pub fn deviation_percent(value: f64, reference: f64) -> Option<f64> {
    (reference.is_finite() && reference != 0.0).then(|| 100.0 * (value - reference) / reference)
}

/// Cp of each gauge and the overall Cp of a plate run.
///
/// Cp is the transducer reading's peak (the face and time constant of the
/// case file, see [`mps_core::gauge`]); [`plate_raw_cps`] gives the raw
/// one-particle peaks.
pub fn plate_cps(run: &PlateRun) -> (Vec<f64>, f64, usize) {
    let readings: Vec<f32> = run.readings.iter().map(|r| r.0).collect();
    gauge_cps(&readings, run.q)
}

/// Cp of each gauge's largest reading (Pa) at dynamic pressure `q`, the
/// overall Cp and its gauge (the first of the largest readings).
pub fn gauge_cps(reading_max: &[f32], q: f64) -> (Vec<f64>, f64, usize) {
    let cps: Vec<f64> = reading_max.iter().map(|&r| cp(r, q)).collect();
    let mut best = 0usize;
    for (k, &r) in reading_max.iter().enumerate() {
        if r > reading_max[best] {
            best = k;
        }
    }
    (cps.clone(), cps.get(best).copied().unwrap_or(0.0), best)
}

/// Cp of each gauge's raw point peak (the largest one-step pressure of the
/// particles at the gauge), printed beside the transducer Cp.
pub fn plate_raw_cps(run: &PlateRun) -> Vec<f64> {
    run.gauges.iter().map(|g| cp(g.1, run.q)).collect()
}
