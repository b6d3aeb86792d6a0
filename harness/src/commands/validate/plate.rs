//! The plate's sections of `harness validate`: the impulse of each
//! gauge's face, the Cp against the like-for-like reference, the impulse
//! at every angle.

use super::*;

/// The 0-degree impact against the pressure impulse of potential flow
/// ([`crate::analysis::impulse`]) for the same tank, the acoustic limit of the
/// solver's own compressibility, and the energy budget: summary rows and a
/// report section; writes `plate_0deg_impulse.svg` and
/// `plate_0deg_energy.svg`.
pub(super) fn impulse_section(
    p0: &PlateRun,
    put: &dyn Fn(&str, String) -> Result<(), HarnessError>,
) -> Result<(String, String), HarnessError> {
    use crate::analysis::impulse::{ImpulseProblem, Reference};
    let c = &p0.case;
    let problem = ImpulseProblem::for_plate(c);
    // The contact problem, and the same model once the plate has moved on
    // for the window (its momentum `m_a(U t) U`, the reference). 60 cells
    // per half-width: 0.5 mm, on which the plate's edges and the tank's
    // centre fall on cell faces.
    let contact = Reference::new(problem, 60);
    let sunk = ImpulseProblem {
        sunk: problem.u * IMPULSE_WINDOW,
        ..problem
    };
    let reference = Reference::new(sunk, 60);
    let (gi, fi) = p0.impulse(IMPULSE_WINDOW);
    let mut sum = String::new();
    let mut body = String::new();
    let mut table = String::from("| where | MPS (2 ms window) | potential flow at the contact | potential flow over the window | deviation from the window value |\n| --- | ---: | ---: | ---: | ---: |\n");
    let mut all_ok = true;
    let mut centre = (f64::NAN, f64::NAN);
    let mut pts = Vec::new();
    for (k, g) in p0.gauges.iter().enumerate() {
        let x = g.0 as f64;
        let r = reference.at(problem.x_c + x);
        let d = (gi[k] - r) / r;
        if x.abs() < 1e-9 {
            centre = (gi[k], d);
        }
        all_ok &= d.abs() <= IMPULSE_TOLERANCE;
        pts.push((x, gi[k]));
        let _ = writeln!(
            table,
            "| gauge {k} (x = {x:+.3} m) | {:.2} Pa s | {:.2} Pa s | {r:.2} Pa s | {:+.1} % |",
            gi[k],
            contact.at(problem.x_c + x),
            100.0 * d
        );
    }
    let fr = reference.plate_total();
    let fd = (fi - fr) / fr;
    all_ok &= fd.abs() <= IMPULSE_TOLERANCE;
    let _ = writeln!(
        table,
        "| whole plate (force) | {fi:.3} N s/m | {:.3} N s/m | {fr:.3} N s/m | {:+.1} % |",
        contact.plate_total(),
        100.0 * fd
    );
    let _ = writeln!(
        sum,
        "| plate 0 deg pressure impulse vs potential flow | centre {:+.1} %, plate {:+.1} % | within {:.0} % | {} |",
        100.0 * centre.1,
        100.0 * fd,
        100.0 * IMPULSE_TOLERANCE,
        pf(all_ok)
    );
    // The acoustic limit of the solver's own compressibility.
    let alpha = c.config.compressibility as f64;
    let cp_ac = if alpha > 0.0 {
        2.0 / (c.config.rho as f64 * alpha).sqrt() / c.velocity as f64
    } else {
        f64::INFINITY
    };
    let raw = p0.raw_cp();
    let ac_ok = raw < cp_ac;
    let _ = writeln!(
        sum,
        "| plate 0 deg raw peak vs the acoustic limit | raw Cp {raw:.1} (transducer {:.1}) | {ACOUSTIC} = {cp_ac:.0} | {} |",
        p0.cp(),
        pf(ac_ok)
    );
    // Energy.
    let (ex, ext) = p0.energy_excess();
    let e0 = p0.history.first().map(|h| h.energy).unwrap_or_default();
    let el = p0.history.last().map(|h| h.energy).unwrap_or_default();
    let w = el.work.forced - e0.work.forced;
    let tol = 0.02 * w.abs() + 2.0e-3;
    let e_ok = ex <= tol;
    let _ = writeln!(
        sum,
        "| plate 0 deg energy created (E - E0 - W_plate) | largest {ex:+.4} J/m at {ext:.4} s (W_plate {w:.3} J/m) | <= 2 % of W_plate + 0.002 J/m | {} |",
        pf(e_ok)
    );
    let xs: Vec<f64> = (0..=120)
        .map(|i| -problem.b + 2.0 * problem.b * i as f64 / 120.0)
        .collect();
    put(
        "plate_0deg_impulse.svg",
        plot::xy_plot(
            "Plate at 0 deg: pressure impulse along the plate",
            "x along the plate from its centre (m)",
            "pressure impulse (Pa s)",
            &[
                (
                    "potential flow, this tank, over the window".to_string(),
                    Style::Line,
                    xs.iter()
                        .map(|&x| (x, reference.at(problem.x_c + x)))
                        .collect(),
                ),
                (
                    "potential flow, this tank, at the contact".to_string(),
                    Style::Line,
                    xs.iter()
                        .map(|&x| (x, contact.at(problem.x_c + x)))
                        .collect(),
                ),
                (
                    "potential flow, half-space".to_string(),
                    Style::Dots,
                    xs.iter()
                        .map(|&x| {
                            (
                                x,
                                crate::analysis::impulse::half_space(
                                    problem.rho,
                                    problem.u,
                                    problem.b,
                                    x,
                                ),
                            )
                        })
                        .collect(),
                ),
                (
                    "MPS gauges, 2 ms from contact".to_string(),
                    Style::Points,
                    pts,
                ),
            ],
            true,
        )?,
    )?;
    let t: Vec<f64> = p0.history.iter().map(|h| h.time).collect();
    let series = |f: &dyn Fn(&mps_core::Energy) -> f64| -> Vec<(f64, f64)> {
        t.iter()
            .zip(&p0.history)
            .map(|(t, h)| (*t, f(&h.energy)))
            .collect()
    };
    put(
        "plate_0deg_energy.svg",
        plot::xy_plot(
            "Plate at 0 deg: energy budget of the water (J/m, from the start)",
            "time (s)",
            "energy (J/m)",
            &[
                (
                    "kinetic".to_string(),
                    Style::Line,
                    series(&|e| e.fluid_kinetic),
                ),
                (
                    "kinetic + potential - start".to_string(),
                    Style::Line,
                    series(&|e| e.total() - e0.total()),
                ),
                (
                    "work of the plate".to_string(),
                    Style::Dots,
                    series(&|e| e.work.forced - e0.work.forced),
                ),
                (
                    "created: E - E0 - W".to_string(),
                    Style::Line,
                    series(&|e| e.excess_over(&e0)),
                ),
            ],
            false,
        )?,
    )?;
    let _ = writeln!(
        body,
        "## Plate at 0 degrees: pressure impulse, acoustic limit, energy ({})\n\nThe pressure impulse `integral p dt` over {} ms from the contact (the first step whose plate force exceeds 5 % of its largest) against potential flow for the same tank (Laplace's equation for the impulse, zero on the free surface, `rho U` on the wetted plate; `harness::analysis::impulse`, finite volumes extrapolated to zero cell size; the half-space closed form `rho U sqrt(b^2 - x^2)` for scale). The plate moves on at `U` during the window: the reference is the same linear model with the plate sunk `U t` = {:.2} mm (rounded to whole cells; its momentum `m_a(U t) U`, von Karman's added-mass argument), the contact value beside it. Contact at {:.5} s. Tolerance {:.0} %.\n\n{table}\n![pressure impulse](plate_0deg_impulse.svg)\n\nRaw one-particle peak Cp {raw:.1} (transducer Cp {:.1}) against the acoustic limit {ACOUSTIC} = {cp_ac:.0}: **{}**. Energy: largest `E - E0 - W_plate` {ex:+.4} J/m at {ext:.4} s, with the plate's work {w:.3} J/m: **{}**.\n\n![energy budget](plate_0deg_energy.svg)\n",
        pf(all_ok),
        1000.0 * IMPULSE_WINDOW,
        1000.0 * sunk.sunk,
        p0.contact_time(),
        100.0 * IMPULSE_TOLERANCE,
        p0.cp(),
        pf(ac_ok),
        pf(e_ok)
    );
    Ok((sum, body))
}

/// The plate's transducer Cp at 2-10 degrees against the like-for-like
/// reference, per gauge: summary row, report section, `plate_cp_reference.csv`
/// and `plate_cp_reference.svg`.
pub(super) fn plate_reference_section(
    plates: &[PlateRun],
    likes: &[Result<PlateReference, String>],
    put: &dyn Fn(&str, String) -> Result<(), HarnessError>,
) -> Result<(String, String), HarnessError> {
    let ng = plates.first().map(|p| p.gauges.len()).unwrap_or(0);
    let mut table = String::from("| alpha (deg) |");
    let mut rule = String::from("| ---: |");
    for g in 0..ng {
        let _ = write!(table, " gauge {g}: MPS / ref. / deviation |");
        rule.push_str(" --- |");
    }
    table.push_str(" wetting (ms) | wedge point peak (classic) |\n");
    let _ = writeln!(table, "{rule} ---: | ---: |");
    let mut csv = String::from("alpha_deg,gauge,local_x_m,cp_mps,t_peak_s,cp_reference,t_reference_s,deviation_percent,cp_reference_outer_only,cp_reference_half_space,wedge_point_peak_cp\n");
    let mut all_ok = true;
    let mut worst = (0.0f64, String::new());
    let mut mps_pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ng];
    let mut ref_pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ng];
    let mut overall = Vec::new();
    let mut missing = Vec::new();
    for (p, like) in plates.iter().zip(likes) {
        let a = p.case.angle_deg as f64;
        if !(a > 0.0) {
            continue;
        }
        let cps = p.gauge_cps();
        overall.push((a, p.cp()));
        let l = match like {
            Ok(l) => l,
            Err(e) => {
                missing.push(format!("{a} deg: {e}"));
                continue;
            }
        };
        let _ = write!(table, "| {a} |");
        for (k, cp) in cps.iter().enumerate() {
            let r = &l.gauges[k];
            let rc = r.cp.unwrap_or(f64::NAN);
            let d = (cp - rc) / rc;
            all_ok &= d.abs() <= PLATE_TOLERANCE;
            if d.abs() > worst.0.abs() {
                worst = (d, format!("{a} deg gauge {k}"));
            }
            mps_pts[k].push((a, *cp));
            ref_pts[k].push((a, rc));
            let flag = if d.abs() > PLATE_TOLERANCE {
                " **beyond 15 %**"
            } else {
                ""
            };
            let _ = write!(table, " {cp:.1} / {rc:.1} / {:+.1} %{flag} |", 100.0 * d);
            let _ = writeln!(
                csv,
                "{a},{k},{},{cp},{},{rc},{},{},{},{},{}",
                r.local_x,
                p.readings[k].1,
                r.t_peak.unwrap_or(f64::NAN),
                100.0 * d,
                r.cp_outer.unwrap_or(f64::NAN),
                r.cp_half_space.unwrap_or(f64::NAN),
                wagner_cp(a)
            );
        }
        let _ = writeln!(
            table,
            " {:.2} | {:.1} |",
            1e3 * l.wetting_time,
            wagner_cp(a)
        );
    }
    all_ok &= missing.is_empty();
    put("plate_cp_reference.csv", csv)?;
    let label = |k: usize, what: &str| {
        let x = plates.first().map(|p| p.gauges[k].0).unwrap_or(0.0);
        format!("{what} gauge {k} (x = {x:+.3} m)")
    };
    put(
        "plate_cp_reference.svg",
        plot::cp_vs_angle(
            &overall,
            &(0..ng)
                .map(|k| (label(k, "MPS"), mps_pts[k].clone()))
                .collect::<Vec<_>>(),
            &(0..ng)
                .map(|k| (label(k, "reference,"), ref_pts[k].clone()))
                .collect::<Vec<_>>(),
            wagner_cp,
        )?,
    )?;
    let mut sum = String::new();
    let _ = writeln!(
        sum,
        "| plate transducer Cp vs the one-sided Wagner plate read by the same transducer, 2-10 deg, every gauge | largest deviation {:+.1} % ({}){} | every gauge within {:.0} % | {} |",
        100.0 * worst.0,
        worst.1,
        if missing.is_empty() { String::new() } else { format!("; no reference: {}", missing.join("; ")) },
        100.0 * PLATE_TOLERANCE,
        pf(all_ok)
    );
    let mut body = String::new();
    let _ = writeln!(
        body,
        "## Plate Cp against the like-for-like reference, 2-10 degrees ({})\n\nCp = P_max / (0.5 rho U^2) of each gauge's transducer reading (the case file's face and time constant) against the {REFERENCE_NAME} (`harness::analysis::wagner_plate`: the linear theory of the one-sided entry, the contact point running up the plate at about 4U/(3 tan alpha), the jet-root inner solution matched to it, solved in the case's tank and averaged over the same face, through the same first-order filter). The theory leaves out terms of relative order 3 tan(alpha)/4 (2.6 % at 2 deg, 13 % at 10 deg), and it treats the plate as thin: the case's plate is `plate.ny` l0 thick, and a thinner plate reads lower (docs/impact-physics.md, \"The plate's thickness\"). Tolerance {:.0} % at every gauge; deviations beyond it are marked. Wagner's (1932) point peak of a symmetric wedge is shown for scale only: it is microns wide and no transducer reads it.\n\n{table}\n![Cp against the reference](plate_cp_reference.svg)\n",
        pf(all_ok),
        100.0 * PLATE_TOLERANCE
    );
    Ok((sum, body))
}

/// The pressure impulse of each gauge's face average from the contact to
/// full wetting (plus the 0-degree window) at every angle, against the flat
/// plate's impulse in the tank: summary row, report section,
/// `plate_impulse_angles.csv` and `plate_impulse_angles.svg`.
pub(super) fn impulse_angles_section(
    plates: &[PlateRun],
    likes: &[Result<PlateReference, String>],
    put: &dyn Fn(&str, String) -> Result<(), HarnessError>,
) -> Result<(String, String), HarnessError> {
    use crate::analysis::impulse::{ImpulseProblem, Reference};
    let Some(first) = plates.first() else {
        return Ok((String::new(), String::new()));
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
    let mut all_ok = true;
    let mut worst = (0.0f64, String::new());
    let mut pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ng];
    let mut ref_pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ng];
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
            let d = (v - r) / r;
            all_ok &= d.abs() <= IMPULSE_TOLERANCE;
            if d.abs() > worst.0.abs() {
                worst = (d, format!("{a} deg gauge {k}"));
            }
            pts[k].push((a, *v));
            ref_pts[k].push((a, r));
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
            ref_pts[k].clone(),
        ));
        series.push((format!("MPS, gauge {k}"), Style::Points, pts[k].clone()));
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
    let mut sum = String::new();
    let _ = writeln!(
        sum,
        "| plate pressure impulse at every gauge, 0-10 deg, vs the flat plate's in the tank | largest deviation {:+.1} % ({}) | within {:.0} % | {} |",
        100.0 * worst.0,
        worst.1,
        100.0 * IMPULSE_TOLERANCE,
        pf(all_ok)
    );
    let mut body = String::new();
    let _ = writeln!(
        body,
        "## Plate: pressure impulse at every angle ({})\n\nIn linear theory the time integral of the pressure at a point of the plate, from the contact to full wetting, is the pressure impulse of the flat plate striking the water there, whatever the angle (`harness::analysis::wagner_plate`, tested on its own). Measured: the integral of each gauge's face average (the transducer's input, before its low-pass) from the contact of the plate's lower edge with the still surface to the full wetting of the reference in this tank, plus the {} ms window of the 0-degree check (in which the plate sinks {:.2} mm; the 0-degree impulse is spread over it). Reference: the flat plate's impulse in this tank with the plate where it is at the window's end (von Karman's added-mass argument, as at 0 degrees: the lower edge `U t` deep, the bottom inclined at alpha, clamped at the still surface; `harness::analysis::impulse`, finite volumes on a staircase bottom, extrapolated to zero cell size), averaged over the same face; the linear identity's value (the flat plate at the contact, no sinking) beside it. The plate sinks by up to {:.1} mm before it is fully wet at 10 deg, so the sinking matters as much as the angle. The quadratic terms of Bernoulli's equation are left out, of relative order `U t / L`. Tolerance {:.0} %.\n\n{table}\n![impulse against angle](plate_impulse_angles.svg)\n",
        pf(all_ok),
        1e3 * IMPULSE_WINDOW,
        1e3 * first.case.velocity as f64 * IMPULSE_WINDOW,
        1e3 * plates
            .iter()
            .zip(likes)
            .filter_map(|(p, l)| l.as_ref().ok().map(|l| p.case.velocity as f64 * l.wetting_time))
            .fold(0.0f64, f64::max),
        100.0 * IMPULSE_TOLERANCE
    );
    Ok((sum, body))
}
