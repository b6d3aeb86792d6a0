//! The plate at 8 and 10 degrees: the raw one-particle load (the largest
//! traction of the particle columns at a gauge's point, before the
//! transducer's face and low-pass) against the like-for-like reference's
//! composite point peak `(bdot/U)^2 = 16/(9 tan^2 alpha)`. A physical point
//! pressure cannot exceed it by much (the tank raises `bdot` near full
//! wetting); a load that does is a spike of the discrete scheme (issue 26,
//! point 4: at most 1.5 times the point peak). The particle's own pressure
//! (the former raw peak) is reported beside it.

use super::{Check, Inputs, Put, RunKey, Runs, Section, Verdict};
use crate::error::HarnessError;

/// The angles of the check (degrees).
pub const RAW_PEAK_ANGLES: [f32; 2] = [8.0, 10.0];
/// The largest raw peak allowed, in multiples of the point peak.
pub const RAW_PEAK_FACTOR: f64 = 1.5;

/// The check: the plates at [`RAW_PEAK_ANGLES`].
pub const CHECK: Check = Check::new(|| RAW_PEAK_ANGLES.map(RunKey::Plate).to_vec(), judge);

/// The raw peak of each plate run against [`RAW_PEAK_FACTOR`] times its point peak.
fn judge(_: &Inputs, runs: &Runs, _: &Put) -> Result<Section, HarnessError> {
    let mut pass = true;
    let mut measured = Vec::new();
    let mut rows = String::new();
    for a in RAW_PEAK_ANGLES {
        let p = runs.plate(a)?;
        let point = runs
            .plate_reference(a)?
            .as_ref()
            .map(|r| r.point_peak_cp)
            .unwrap_or(f64::NAN);
        // Judged on the load: what a particle-scale sensor would read (the
        // particle's own pressure, a PPE unknown, beside it).
        let ratio = p.raw_load_cp() / point;
        pass &= ratio <= RAW_PEAK_FACTOR;
        measured.push(format!(
            "{a} deg raw load Cp {:.1} = {ratio:.2} x {point:.1} (raw particle pressure {:.1})",
            p.raw_load_cp(),
            p.raw_cp()
        ));
        rows.push_str(&format!(
            "| {a} | {:.1} | {:.1} | {:.1} | {point:.1} | {ratio:.2} |\n",
            p.raw_load_cp(),
            p.raw_cp(),
            p.cp()
        ));
    }
    let body = format!(
        "## Plate: the raw one-particle peak at 8 and 10 degrees ({})\n\nThe largest raw one-particle load over `0.5 rho U^2`, unfiltered: the traction of the particle columns at a gauge's point (`mps_core::gauge::Gauge::point_traction_max`, the water's force on those columns over their width), against the composite point peak of the like-for-like reference, `(bdot/U)^2 = 16/(9 tan^2 alpha)` on the half-space (`harness::analysis::wagner_plate`). Above it by more than {RAW_PEAK_FACTOR} times, the load carries spikes that no transducer of the tank test would read. Beside it: the largest pressure of a gauge particle (a PPE unknown of the wall, not its load: docs/impact-physics.md) and the transducer Cp.\n\n| alpha (deg) | raw load Cp | raw particle pressure Cp | transducer Cp | point peak | raw load / point |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n{rows}\n",
        super::pass_fail(pass)
    );
    Ok(Section {
        verdicts: vec![Verdict {
            what: "plate raw one-particle load vs the like-for-like point peak, 8 and 10 deg"
                .into(),
            measured: measured.join(", "),
            tolerance: format!("<= {RAW_PEAK_FACTOR} x the point peak"),
            pass,
        }],
        body,
    })
}
