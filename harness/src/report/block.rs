//! The block runs' reports: one density, and the three of `harness block
//! all` with the paper's final states.

use super::*;
use crate::analysis::trend::linear_fit;

/// The printed report and the JSON summary of a block run.
pub fn block_report(o: &Outcome, b: &BlockOutcome) -> (String, Value) {
    let mut t = String::new();
    let _ = writeln!(t, "{}: block density {} kg/m^3", o.name, b.case.density);
    let _ = writeln!(t, "{}", run_line(o));
    let _ = writeln!(
        t,
        "  impact peak at the block's bottom centre (gauge 0): {:.1} Pa at t = {:.4} s",
        b.impact_peak, b.impact_time
    );
    let _ = writeln!(
        t,
        "    (largest reading from the release until t = {:.4} s, when {})",
        b.window_end_time,
        b.window_end.describe()
    );
    if let Some(g) = o.gauges.first() {
        let _ = writeln!(
            t,
            "  maximum of gauge 0 over the whole run: {:.1} Pa at t = {:.4} s",
            g.max, g.t_max
        );
    }
    let BlockOutcome {
        final_bottom: bottom,
        final_top: top,
        still_water,
        floor,
        min_bottom,
        ..
    } = b;
    let state = b.state.as_str();
    let _ = writeln!(
        t,
        "  final state: {state} (bottom row y = {bottom:.4} m, top row y = {top:.4} m; still-water level {still_water:.4} m, floor layer y = {floor:.4} m; lowest bottom during the run {min_bottom:.4} m)"
    );
    let _ = writeln!(
        t,
        "  largest tilt: {:.2} deg at t = {:.4} s",
        b.max_tilt.0.to_degrees(),
        b.max_tilt.1
    );
    let _ = writeln!(t, "{}", outputs_line(o));
    let summary = json!({
        "case": o.name, "kind": "block", "case_file": shown(&o.source),
        "density_kg_m3": b.case.density, "gap_m": b.case.gap,
        "block_particles": [b.case.block_nx, b.case.block_ny],
        "fluid_particles": [b.case.fluid_nx, b.case.fluid_ny],
        "lattice": match b.case.packing { mps_core::cases::Packing::Square => "square", mps_core::cases::Packing::Triangular => "triangular" },
        "tank": {"inner_width_l0": b.case.tank.inner_width, "side_height_l0": b.case.tank.side_height,
                 "wall_layers": b.case.tank.wall_layers, "dummy_layers": b.case.tank.dummy_layers},
        "config": config_json(&b.case.config),
        "counts": counts_json(o), "run": run_json(o),
        "impact_peak": {
            "pressure_pa": b.impact_peak, "time_s": b.impact_time,
            "window_end_time_s": b.window_end_time, "window_end": b.window_end.describe(),
            "definition": "largest reading of gauge 0 (bottom centre) from the release until the block stops descending or its bottom row comes within analysis.floor_clearance_l0 of the floor",
            "floor_clearance_l0": b.analysis.floor_clearance_l0,
        },
        "run_maximum": o.gauges.first().map(|g| json!({"pressure_pa": g.max, "time_s": g.t_max})),
        "final": {
            "state": b.state.as_str(), "bottom_y_m": b.final_bottom, "top_y_m": b.final_top,
            "centre_m": [b.final_centre.0, b.final_centre.1], "velocity_m_s": [b.final_velocity.0, b.final_velocity.1],
            "still_water_level_m": b.still_water, "floor_layer_y_m": b.floor, "lowest_bottom_y_m": b.min_bottom,
            "bottom_contact_l0": b.analysis.bottom_contact_l0,
        },
        "largest_tilt": {"angle_deg": b.max_tilt.0.to_degrees(), "time_s": b.max_tilt.1},
        "outputs": outputs_json(o),
    });
    (t, summary)
}

/// What the paper reports for the block densities it ran.
pub fn paper_state(density: f32) -> Option<FinalState> {
    if density == 500.0 {
        Some(FinalState::Floats)
    } else if density == 1000.0 {
        Some(FinalState::Hangs)
    } else if density == 2000.0 {
        Some(FinalState::HitsBottom)
    } else {
        None
    }
}

/// The table of several block runs, the fit and the JSON.
pub fn block_all_report(runs: &[(&Outcome, &BlockOutcome)]) -> (String, Value) {
    let mut t = String::new();
    let _ = writeln!(t, "block drops: impact peak at the bottom centre against density (paper fig. 8: it grows linearly)");
    let _ = writeln!(
        t,
        "  {:>16} {:>17} {:>11} {:>12} {:>13} {:>10} {:>24}",
        "density (kg/m^3)",
        "impact peak (Pa)",
        "t_peak (s)",
        "final state",
        "bottom y (m)",
        "top y (m)",
        "paper (section 4.1)"
    );
    let mut rows = Vec::new();
    for (o, b) in runs {
        let paper = paper_state(b.case.density);
        let agree = match paper {
            Some(s) if s == b.state => format!("{} (agrees)", s.as_str()),
            Some(s) => format!("{} (DIFFERS)", s.as_str()),
            None => "-".into(),
        };
        let _ = writeln!(
            t,
            "  {:>16} {:>17.1} {:>11.4} {:>12} {:>13.4} {:>10.4} {:>24}",
            b.case.density,
            b.impact_peak,
            b.impact_time,
            b.state.as_str(),
            b.final_bottom,
            b.final_top,
            agree
        );
        rows.push(json!({
            "case": o.name, "density_kg_m3": b.case.density, "impact_peak_pa": b.impact_peak,
            "impact_time_s": b.impact_time, "final_state": b.state.as_str(),
            "paper_final_state": paper.map(|s| s.as_str()), "final_bottom_y_m": b.final_bottom,
            "final_top_y_m": b.final_top, "wall_seconds": o.wall_seconds,
        }));
    }
    let xs: Vec<f64> = runs.iter().map(|(_, b)| b.case.density as f64).collect();
    let ys: Vec<f64> = runs.iter().map(|(_, b)| b.impact_peak as f64).collect();
    let fit = linear_fit(&xs, &ys);
    let fit_json = match fit {
        Some((a, b, r2)) => {
            let _ = writeln!(
                t,
                "  least-squares fit: P_peak = {a:.1} Pa + {b:.4} Pa/(kg/m^3) x density, R^2 = {r2:.4} ({} points)",
                xs.len()
            );
            json!({"intercept_pa": a, "slope_pa_per_kg_m3": b, "r_squared": r2, "points": xs.len()})
        }
        None => {
            let _ = writeln!(
                t,
                "  least-squares fit: needs at least two different densities"
            );
            Value::Null
        }
    };
    let st = still_water_line(runs);
    let _ = write!(t, "{st}");
    (t, json!({"runs": rows, "fit": fit_json}))
}

pub(super) fn still_water_line(runs: &[(&Outcome, &BlockOutcome)]) -> String {
    match runs.first() {
        Some((_, b)) => format!(
            "  final states from the final body position: still-water level {:.4} m, floor layer {:.4} m, \"hits bottom\" within {} l0 of the floor\n",
            b.still_water, b.floor, b.analysis.bottom_contact_l0
        ),
        None => String::new(),
    }
}
