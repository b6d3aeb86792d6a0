//! The plate at 0-10 degrees: the pressure impulse of each gauge's face
//! from the contact to full wetting (plus the 0 degree window) against the
//! flat plate's impulse in the tank; writes `plate_impulse_angles.csv` and
//! `plate_impulse_angles.svg`.

use super::plate_impulse::{IMPULSE_TOLERANCE, IMPULSE_WINDOW};
use super::plate_reference::{angle_runs, judge_angles, GaugeTally};
use super::{pass_fail, Check, Put, Section, Verdict};
use crate::analysis::impulse::{ImpulseProblem, Reference};
use crate::analysis::wagner_plate::PlateReference;
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::run::validation::PlateRun;
use std::fmt::Write as _;

/// The check: the plates of [`angle_runs`].
pub const CHECK: Check = Check::new(angle_runs, |_, runs, put| judge_angles(runs, put, section));

/// The pressure impulse of each gauge's transducer input (its face
/// traction, or its face's particle pressures) from the contact to
/// full wetting (plus the 0-degree window) at every angle, against the flat
/// plate's impulse in the tank: summary row, report section,
/// `plate_impulse_angles.csv` and `plate_impulse_angles.svg`.
fn section(
    plates: &[&PlateRun],
    likes: &[&Result<PlateReference, String>],
    put: &Put,
) -> Result<Section, HarnessError> {
    let Some(first) = plates.first() else {
        return Ok(Section::default());
    };
    let face = first.case.sensor_face as f64;
    let ng = first.gauges.len();
    // A reference's impulse averaged over a gauge's face (x along the
    // plate from its centre, projected on the horizontal by cos alpha).
    let face_avg = |r: &Reference, p: &ImpulseProblem, x: f64, ca: f64| {
        let n = 50;
        (0..n)
            .map(|i| {
                let s = x - 0.5 * face + face * (i as f64 + 0.5) / n as f64;
                r.at(p.x_c + (s * ca).clamp(-p.b, p.b))
            })
            .sum::<f64>()
            / n as f64
    };
    let mut table = String::from("| alpha (deg) | window (ms from contact) | plate's depth at the end: centre, lower edge (mm) |");
    let mut rule = String::from("| ---: | ---: | ---: |");
    for g in 0..ng {
        let _ = write!(
            table,
            " gauge {g}: MPS / reference / at contact (Pa s), deviation |"
        );
        rule.push_str(" --- |");
    }
    table.push('\n');
    let _ = writeln!(table, "{rule}");
    let mut csv = String::from("alpha_deg,gauge,local_x_m,t0_s,t1_s,impulse_mps_pa_s,impulse_reference_pa_s,impulse_at_contact_pa_s,deviation_percent\n");
    let mut tally = GaugeTally::new(ng, IMPULSE_TOLERANCE);
    for (p, like) in plates.iter().zip(likes) {
        let a = p.case.angle_deg as f64;
        let (sa, ca) = (a.to_radians().sin(), a.to_radians().cos());
        let (t0, wet) = match like {
            Ok(l) => (l.contact_time, l.wetting_time),
            Err(_) => (p.contact_time(), 0.0),
        };
        let t1 = t0 + wet + IMPULSE_WINDOW;
        // The flat plate's problem in this tank (its horizontal
        // projection), at the contact and at its position at the window's
        // end: the lower edge U (t1 - t0) deep, the bottom inclined at
        // alpha, clamped at the still surface.
        let flat = ImpulseProblem::for_plate(&p.case);
        let contact_p = ImpulseProblem {
            b: flat.b * ca,
            ..flat
        };
        let lower_depth = contact_p.u * (t1 - t0);
        let end_p = ImpulseProblem {
            sunk: lower_depth - contact_p.b * sa / ca,
            slope: sa / ca,
            ..contact_p
        };
        let reference = Reference::new(end_p, 60);
        let contact = Reference::new(contact_p, 60);
        let imp = p.face_impulse(t0, t1);
        let _ = write!(
            table,
            "| {a} | 0 - {:.2} | {:.2}, {:.2} |",
            1e3 * (t1 - t0),
            1e3 * end_p.sunk.max(0.0),
            1e3 * lower_depth
        );
        for (k, v) in imp.iter().enumerate() {
            let x = p.gauges[k].0 as f64;
            let r = face_avg(&reference, &end_p, x, ca);
            let rc = face_avg(&contact, &contact_p, x, ca);
            let d = tally.add(a, k, *v, r);
            let _ = write!(table, " {v:.2} / {r:.2} / {rc:.2}, {:+.1} % |", 100.0 * d);
            let _ = writeln!(csv, "{a},{k},{x},{t0},{t1},{v},{r},{rc},{}", 100.0 * d);
        }
        table.push('\n');
    }
    put("plate_impulse_angles.csv", csv)?;
    let mut series: Vec<(String, Style, Vec<(f64, f64)>)> = Vec::new();
    for (k, g) in first.gauges.iter().enumerate() {
        let x = g.0 as f64;
        series.push((
            format!("reference at the window's end, gauge {k} (x = {x:+.3} m)"),
            Style::Line,
            tally.reference[k].clone(),
        ));
        series.push((
            format!("MPS, gauge {k}"),
            Style::Points,
            tally.mps[k].clone(),
        ));
    }
    put(
        "plate_impulse_angles.svg",
        plot::xy_plot(
            "Plate: pressure impulse of each gauge's face from contact to full wetting (+2 ms), against the angle",
            "incident angle alpha (deg)",
            "integral p dt over the face (Pa s)",
            &series,
            true,
        )?,
    )?;
    let verdict = Verdict {
        what: "plate pressure impulse at every gauge, 0-10 deg, vs the flat plate's in the tank"
            .into(),
        measured: tally.largest(),
        tolerance: format!("within {:.0} %", 100.0 * IMPULSE_TOLERANCE),
        pass: tally.all_ok,
    };
    let mut body = String::new();
    let _ = writeln!(
        body,
        "## Plate: pressure impulse at every angle ({})\n\nIn linear theory the time integral of the pressure at a point of the plate, from the contact to full wetting, is the pressure impulse of the flat plate striking the water there, whatever the angle (`harness::analysis::wagner_plate`, tested on its own). Measured: the integral of each gauge's transducer input before its low-pass (the case file's `sensor`: the face traction, or the face's particle pressures) from the contact of the plate's lower edge with the still surface to the full wetting of the reference in this tank, plus the {} ms window of the 0-degree check (in which the plate sinks {:.2} mm; the 0-degree impulse is spread over it). Reference: the flat plate's impulse in this tank with the plate where it is at the window's end (von Karman's added-mass argument, as at 0 degrees: the lower edge `U t` deep, the bottom inclined at alpha, clamped at the still surface; `harness::analysis::impulse`, finite volumes on a staircase bottom, extrapolated to zero cell size), averaged over the same face; the linear identity's value (the flat plate at the contact, no sinking) beside it. The plate sinks by up to {:.1} mm before it is fully wet at 10 deg, so the sinking matters as much as the angle. The quadratic terms of Bernoulli's equation are left out, of relative order `U t / L`. Tolerance {:.0} %.\n\n{table}\n![impulse against angle](plate_impulse_angles.svg)\n",
        pass_fail(tally.all_ok),
        1e3 * IMPULSE_WINDOW,
        1e3 * first.case.velocity as f64 * IMPULSE_WINDOW,
        1e3 * plates
            .iter()
            .zip(likes)
            .filter_map(|(p, l)| l.as_ref().ok().map(|l| p.case.velocity as f64 * l.wetting_time))
            .fold(0.0f64, f64::max),
        100.0 * IMPULSE_TOLERANCE
    );
    Ok(Section {
        verdicts: vec![verdict],
        body,
    })
}
