//! The plate at 2 to 10 degrees: the energy budget. The scheme must not
//! create energy: the mechanical energy of the water at any time is at most
//! its start plus the work the forced plate has done on it, `E - E0 - W_plate
//! <= 0` up to round-off (the 0 degree run is judged with its impulse, in
//! `plate_impulse`). Reads the runs of the angle checks: no extra run.

use super::{Check, Inputs, Put, RunKey, Runs, Section, Verdict, PLATE_ANGLES};
use crate::error::HarnessError;

/// The check.
pub struct PlateEnergy;

/// Energy created allowed: this fraction of the plate's work...
const OF_WORK: f64 = 0.02;
/// ... plus this much (J/m), the round-off of the f32 state summed in f64.
const FLOOR: f64 = 2.0e-3;

impl Check for PlateEnergy {
    fn runs(&self) -> Vec<RunKey> {
        PLATE_ANGLES.iter().map(|a| RunKey::Plate(*a)).collect()
    }

    fn judge(&self, _: &Inputs, runs: &Runs, _: &Put) -> Result<Section, HarnessError> {
        let (mut pass, mut worst, mut rows) = (true, (f64::NEG_INFINITY, 0.0f32), String::new());
        for (a, p) in PLATE_ANGLES.iter().zip(runs.plates(&PLATE_ANGLES)?) {
            let (created, at) = p.energy_excess();
            let (first, last) = (p.history.first(), p.history.last());
            let work = match (first, last) {
                (Some(s), Some(e)) => e.energy.work.forced - s.energy.work.forced,
                _ => f64::NAN,
            };
            let allowed = OF_WORK * work.abs() + FLOOR;
            // A NaN budget fails: `<=` is false.
            pass &= created <= allowed;
            if !(created <= worst.0) {
                worst = (created, *a);
            }
            rows.push_str(&format!(
                "| {a} | {work:.3} | {created:+.4} | {at:.4} | {allowed:.4} |\n"
            ));
        }
        let body = format!(
            "## Plate: energy created at 2 to 10 degrees ({})\n\nThe largest `E - E0 - W_plate` over each run (J/m): the mechanical energy of the water and the plate above its start and the work of the forced plate. A consistent scheme only dissipates (the pressure correction and the impact remove energy), so it is at most round-off.\n\n| alpha (deg) | W_plate (J/m) | largest created (J/m) | at (s) | allowed (J/m) |\n| ---: | ---: | ---: | ---: | ---: |\n{rows}\n",
            super::pass_fail(pass)
        );
        Ok(Section {
            verdicts: vec![Verdict {
                what: "plate 2-10 deg energy created (E - E0 - W_plate)".into(),
                measured: format!("largest {:+.4} J/m at {} deg", worst.0, worst.1),
                tolerance: format!("<= {} % of W_plate + {FLOOR} J/m", OF_WORK * 100.0),
                pass,
            }],
            body,
        })
    }
}
