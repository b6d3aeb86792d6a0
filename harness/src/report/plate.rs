//! The plate run's report: the page and `summary.json` of `harness plate`.

use super::*;
use mps_core::gauge::Sensor;

/// The printed report and the JSON summary of a plate run. `like` is the
/// like-for-like reference ([`crate::analysis::wagner_plate`]), the printed
/// reference of each gauge; the reference table's row (Wagner's point peak
/// of a symmetric wedge) is printed beside it as the classic, not compared.
pub fn plate_report(o: &Outcome, p: &PlateOutcome, r: &Reference, like: Like) -> (String, Value) {
    let (c, q) = (&p.run.case, p.run.q);
    let angle = c.angle_deg as f64;
    let rc = r.cp_at(angle);
    let (cps, cp_all, best) = plate_cps(&p.run);
    let raw = plate_raw_cps(&p.run);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}: alpha = {} deg, U = {} m/s, 0.5 rho U^2 = {:.3} Pa",
        o.name, c.angle_deg, c.velocity, q
    );
    let _ = writeln!(t, "{}", run_line(o));
    if let Some(g) = o.gauges.first() {
        let _ = writeln!(
            t,
            "  Cp = P_max / (0.5 rho U^2): P_max the largest transducer reading, face {:.3} mm, time constant {:.3} ms, reading the {} (case file: sensor_face_m, sensor_time_constant_s, sensor); raw = one-particle peak of the particle pressure, raw load = one-particle peak of the load on the point's particle columns",
            g.face as f64 * 1000.0,
            g.tau as f64 * 1000.0,
            sensor_name(c.sensor)
        );
    }
    match like {
        Ok(l) => {
            let _ = writeln!(
                t,
                "  ref. Cp: {REFERENCE_NAME}; contact at {:.5} s, full wetting {:.2} ms later; the linear theory leaves out terms of relative order 3 tan(alpha)/4 = {:.1} %",
                l.contact_time,
                1e3 * l.wetting_time,
                100.0 * l.left_out
            );
            // The reference's plate is thin; the case's has a blunt lower
            // edge whose load the linear theory does not hold.
            let _ = writeln!(
                t,
                "  the reference's plate is thin; this one is {:.1} mm thick (plate.ny = {}), whose blunt lower edge the reference leaves out (by the load a 2 mm plate reads -12 to +17 points of deviation from it at -L and the centre and 6-19 points higher at +L, 6-10 deg at l0/2: docs/impact-physics.md, \"The transducer reads the face's traction\")",
                f64::from(c.plate_ny) * f64::from(c.config.kernel.l0) * 1e3,
                c.plate_ny
            );
            if !(angle > 0.0) {
                let _ = writeln!(t, "  at 0 deg the linear load is an impulse (no finite peak to read): `harness validate` compares the pressure impulse at every gauge");
            }
        }
        Err(why) => {
            let _ = writeln!(t, "  ref. Cp: not available for this case ({why})");
        }
    }
    let _ = writeln!(
        t,
        "  classic, not comparable with a transducer: {} = {} ({}; the point peak of a symmetric wedge, microns wide)",
        rc.note,
        ref_cp_text(rc.cp),
        rc.source
    );
    let _ = writeln!(
        t,
        "  {:<6} {:>12} {:>12} {:>11} {:>9} {:>9} {:>10} {:>11} {:>9} {:>11} {:>9}",
        "gauge",
        "x_plate (m)",
        "P_max (Pa)",
        "t_peak (s)",
        "Cp",
        "ref. Cp",
        "deviation",
        "ref. t (s)",
        "raw Cp",
        "t_raw (s)",
        "raw load"
    );
    // The raw one-particle load of each gauge (its point's columns).
    let raw_load: Vec<f64> = (0..o.gauges.len())
        .map(|k| p.run.point_loads.get(k).map_or(0.0, |&v| v as f64 / q))
        .collect();
    // A reference whose peak comes after the run's end is not compared.
    let like_of = |k: usize| like.ok().and_then(|l| l.gauges.get(k));
    let reached = |l: &GaugeReference| l.t_peak.is_some_and(|t| t <= o.time as f64);
    let mut late = false;
    let mut gj = Vec::new();
    for (k, g) in o.gauges.iter().enumerate() {
        let lr = like_of(k);
        late |= lr.is_some_and(|l| l.cp.is_some() && !reached(l));
        let lc = lr.filter(|l| reached(l)).and_then(|l| l.cp);
        let d = lc.and_then(|c| deviation_percent(cps[k], c));
        let _ = writeln!(
            t,
            "  {:<6} {:>12.4} {:>12.1} {:>11.5} {:>9.3} {:>9} {:>10} {:>11} {:>9.1} {:>11.5} {:>9.1}",
            k,
            g.local_x,
            g.reading_max,
            g.reading_t_max,
            cps[k],
            lr.and_then(|l| l.cp)
                .map(|c| format!("{c:.2}"))
                .unwrap_or_else(|| "n/a".into()),
            d.map(|d| format!("{d:+.1}%"))
                .unwrap_or_else(|| if lc.is_none() && late {
                    "not reached"
                } else {
                    "n/a"
                }
                .into()),
            lr.and_then(|l| l.t_peak)
                .map(|t| format!("{t:.5}"))
                .unwrap_or_else(|| "-".into()),
            raw[k],
            g.t_max,
            raw_load[k]
        );
        gj.push(json!({
            "index": k, "local_x_m": g.local_x, "local_y_m": g.local_y,
            "sensor_face_m": g.face, "sensor_time_constant_s": g.tau, "sensor": c.sensor,
            "sensor_p_max_pa": g.reading_max, "sensor_t_max_s": g.reading_t_max,
            "raw_p_max_pa": g.max, "raw_cp": raw[k], "raw_load_cp": raw_load[k], "p_max_pa": g.reading_max,
            "t_max_s": g.t_max, "step_max": g.step_max, "cp": cps[k],
            "reference_cp": lr.and_then(|l| l.cp), "deviation_percent": d,
            "reference": lr.map(|l| json!({
                "from_lower_edge_m": l.from_lower_edge, "cp": l.cp, "t_peak_s": l.t_peak,
                "cp_outer_only": l.cp_outer, "cp_half_space": l.cp_half_space,
                "impulse_pa_s": l.impulse,
            })),
            "wedge_point_peak_cp": num(rc.cp),
        }));
    }
    let g = o.gauges.get(best);
    // The overall row: the largest reading against its gauge's reference.
    let lc_all = like_of(best).filter(|l| reached(l)).and_then(|l| l.cp);
    let d_all = lc_all.and_then(|c| deviation_percent(cp_all, c));
    let _ = writeln!(
        t,
        "  {:<6} {:>12} {:>12.1} {:>11.5} {:>9.3} {:>9} {:>10}",
        "all",
        format!("(gauge {best})"),
        g.map(|g| g.reading_max).unwrap_or(0.0),
        g.map(|g| g.reading_t_max).unwrap_or(0.0),
        cp_all,
        like_of(best)
            .and_then(|l| l.cp)
            .map(|c| format!("{c:.2}"))
            .unwrap_or_else(|| "n/a".into()),
        d_all
            .map(|d| format!("{d:+.1}%"))
            .unwrap_or_else(|| if late { "not reached" } else { "n/a" }.into())
    );
    if late {
        let _ = writeln!(t, "  not reached: the run ends at {:.5} s, before the reference's peak; no deviation computed", o.time);
    }
    let t2 = r.table2_at(angle);
    let mut peak_json = Value::Null;
    match &p.peak {
        Some(pk) => {
            let _ = writeln!(
                t,
                "  fluid particle nearest the bottom centre at the overall peak: t = {:.5} s (step {}), particle {} at {:.2} mm from ({:.4}, {:.4}) m",
                pk.time,
                pk.step,
                pk.particle,
                pk.distance * 1000.0,
                pk.centre.0,
                pk.centre.1
            );
            let _ = writeln!(t, "  {:<11} {:>10} {:>10}", "", "u (m/s)", "v (m/s)");
            let _ = writeln!(t, "  {:<11} {:>10.4} {:>10.4}", "MPS", pk.u, pk.v);
            let mut rj = Value::Null;
            match t2 {
                Some(row) => {
                    let _ = writeln!(
                        t,
                        "  {:<11} {:>10.4} {:>10.4}   {}, {} deg",
                        "reference", row.u, row.v, row.source, row.angle_deg
                    );
                    let (du, dv) = (pk.u as f64 - row.u, pk.v as f64 - row.v);
                    let _ = writeln!(
                        t,
                        "  {:<11} {:>+10.4} {:>+10.4}   (MPS - reference, m/s)",
                        "deviation", du, dv
                    );
                    rj = json!({"u_m_s": row.u, "v_m_s": row.v, "source": row.source, "deviation_u_m_s": du, "deviation_v_m_s": dv});
                }
                None => {
                    let _ = writeln!(
                        t,
                        "  {:<11} {:>10} {:>10}   (Table 2 gives only 0, 2 and 8 deg)",
                        "reference", "-", "-"
                    );
                }
            }
            peak_json = json!({
                "time_s": pk.time, "step": pk.step, "gauge": pk.gauge, "pressure_pa": pk.pressure,
                "particle": pk.particle, "x_m": pk.x, "y_m": pk.y, "u_m_s": pk.u, "v_m_s": pk.v,
                "distance_m": pk.distance, "bottom_centre_m": [pk.centre.0, pk.centre.1], "reference": rj,
            });
        }
        None => {
            let _ = writeln!(t, "  no pressure on the gauges yet: the plate has not reached the water (no peak to report)");
        }
    }
    for po in &r.plot_only {
        let _ = writeln!(t, "  not compared: {} ({})", po.source, po.note);
    }
    let _ = writeln!(t, "{}", outputs_line(o));
    let summary = json!({
        "case": o.name, "kind": "plate", "case_file": shown(&o.source),
        "angle_deg": c.angle_deg, "velocity_m_s": c.velocity, "gap_m": c.gap,
        "gauges_local_x_m": c.gauges, "plate_particles": [c.plate_nx, c.plate_ny],
        "fluid_particles": [c.fluid_nx, c.fluid_ny],
        "tank": {"inner_width_l0": c.tank.inner_width, "side_height_l0": c.tank.side_height,
                 "wall_layers": c.tank.wall_layers, "dummy_layers": c.tank.dummy_layers},
        "config": config_json(&c.config),
        "counts": counts_json(o), "run": run_json(o),
        "dynamic_pressure_pa": q,
        "reference": match like {
            Ok(l) => json!({
                "name": REFERENCE_NAME, "contact_time_s": l.contact_time, "wetting_time_s": l.wetting_time,
                "wetting_time_half_space_s": l.wetting_time_half_space,
                "contact_speed_m_s": [num(l.contact_speed.0), num(l.contact_speed.1)],
                "point_peak_cp": num(l.point_peak_cp), "left_out_relative": l.left_out,
            }),
            Err(why) => json!({"name": REFERENCE_NAME, "unavailable": why}),
        },
        "wedge_point_peak_cp": {"cp": num(rc.cp), "source": rc.source, "note": rc.note,
            "what": "Wagner's point peak of a symmetric wedge of this deadrise: not comparable with a transducer"},
        "gauges": gj,
        "overall": {"gauge": best, "cp": cp_all, "p_max_pa": g.map(|g| g.reading_max), "t_max_s": g.map(|g| g.reading_t_max), "raw_p_max_pa": g.map(|g| g.max),
                    "deviation_percent": d_all},
        "peak_particle": peak_json,
        "final_plate_lowest_y_m": p.final_low_y,
        "not_compared": r.plot_only.iter().map(|p| json!({"source": p.source, "note": p.note})).collect::<Vec<_>>(),
        "outputs": outputs_json(o),
    });
    (t, summary)
}

/// What a sensor reads, for the report's line.
fn sensor_name(s: Sensor) -> &'static str {
    match s {
        Sensor::Traction => "face traction (the water's force on the face over its length)",
        Sensor::Pressure => "face's particle pressures",
    }
}
