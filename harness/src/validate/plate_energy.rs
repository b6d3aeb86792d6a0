//! The plate at 2 to 10 degrees: the energy budget. The scheme must not
//! create energy: the mechanical energy of the water at any time is at most
//! its start plus the work the forced plate has done on it, `E - E0 - W_plate
//! <= 0`, allowed up to round-off and 2 % of `W_plate` (the 0 degree run is
//! judged with its impulse, in `plate_impulse`, by the same [`allowed`]).
//! Reads the runs of the angle checks: no extra run.

use super::{Check, Inputs, Put, RunKey, Runs, Section, Verdict, PLATE_ANGLES};
use crate::error::HarnessError;

/// The check: the plates at [`PLATE_ANGLES`].
pub const CHECK: Check = Check::new(|| PLATE_ANGLES.map(RunKey::Plate).to_vec(), judge);

/// The energy a plate run may create (J/m), given the plate's work `w`:
/// 2 % of it plus 0.002 J/m, the round-off of the f32 state summed in f64
/// (also the 0 degree run's tolerance, in `plate_impulse`).
pub(super) fn allowed(w: f64) -> f64 {
    0.02 * w.abs() + 2.0e-3
}

/// [`allowed`] as the report prints it.
pub(super) const TOLERANCE: &str = "<= 2 % of W_plate + 0.002 J/m";

/// The largest energy created by each plate run against [`allowed`].
fn judge(_: &Inputs, runs: &Runs, _: &Put) -> Result<Section, HarnessError> {
    let (mut pass, mut worst, mut rows) = (true, (f64::NEG_INFINITY, 0.0f32), String::new());
    for (a, p) in PLATE_ANGLES.iter().zip(runs.plates(&PLATE_ANGLES)?) {
        let (created, at) = p.energy_excess();
        let (work, allowed) = (p.forced_work(), allowed(p.forced_work()));
        // A NaN excess (no history) fails: `<=` is false.
        pass &= created <= allowed;
        if !(created <= worst.0) {
            worst = (created, *a);
        }
        rows.push_str(&format!(
            "| {a} | {work:.3} | {created:+.4} | {at:.4} | {allowed:.4} |\n"
        ));
    }
    let body = format!(
        "## Plate: energy created at 2 to 10 degrees ({})\n\nThe largest `E - E0 - W_plate` over each run (J/m): the mechanical energy of the water and the plate above its start and the work of the forced plate. A consistent scheme only dissipates (the pressure correction and the impact remove energy); allowed: round-off and 2 % of W_plate.\n\n| alpha (deg) | W_plate (J/m) | largest created (J/m) | at (s) | allowed (J/m) |\n| ---: | ---: | ---: | ---: | ---: |\n{rows}\n",
        super::pass_fail(pass)
    );
    Ok(Section {
        verdicts: vec![Verdict {
            what: "plate 2-10 deg energy created (E - E0 - W_plate)".into(),
            measured: format!("largest {:+.4} J/m at {} deg", worst.0, worst.1),
            tolerance: TOLERANCE.into(),
            pass,
        }],
        body,
    })
}
