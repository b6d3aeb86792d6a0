//! The wedge run's report: the page of figures against the references, its
//! SVG plots and CSV tables.

use crate::analysis::wedge::{
    self, force_series, Instant, References, Wagner, EXACT_SOURCE, FORCE_FROM,
};
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::report::{num, ppe_phrase};
use crate::run::wedge::WedgeRun;
use serde_json::{json, Value};
use std::fmt::Write as _;

pub fn pct(v: f64, r: f64) -> f64 {
    100.0 * (v - r) / r
}

/// The printed report of a wedge run and its JSON.
pub fn wedge_report(
    name: &str,
    run: &WedgeRun,
    inst: &[Instant],
    r: &References,
    bin_l0: f64,
) -> (String, Value) {
    let c = &run.case;
    let l0 = c.config.kernel.l0 as f64;
    let v = c.velocity as f64;
    let b = c.half_width() as f64;
    let tb = (c.deadrise_deg as f64).to_radians().tan();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{name}: deadrise {} deg, V = {} m/s, l0 = {:.3} mm, half-width {:.1} mm ({} particles a face and layer), gravity ({}, {}) m/s^2",
        c.deadrise_deg,
        v,
        1e3 * l0,
        1e3 * b,
        c.face_particles,
        c.config.physics.gx,
        c.config.physics.gy
    );
    let s = &run.stats;
    let (n, time, steps, wall) = (s.counts.total(), s.time, s.steps, s.wall_seconds);
    let ppe = ppe_phrase(s.unconverged, s.max_iterations, s.out_of_domain);
    let contact = run.contact_time;
    let _ = writeln!(
        t,
        "  {n} particles; simulated {time:.5} s in {steps} steps ({wall:.1} s wall); {ppe}; keel contact at {contact:.5} s"
    );
    let _ = writeln!(
        t,
        "  references: peak Cp {}; Wagner (1932) composite peak Cp {:.2} at x/c = {:.3}; F/(rho V^3 t): Wagner {:.2}, modified Logvinovich model {:.2} (the exact solution's position and force are not tabulated here)",
        r.exact_peak
            .map(|p| format!("{p:.2} ({EXACT_SOURCE})"))
            .unwrap_or_else(|| "exact: not tabulated at this angle".into()),
        r.wagner_peak.0,
        r.wagner_peak.1,
        r.wagner_force,
        r.mlm_force
    );
    let _ = writeln!(
        t,
        "  {:>6} {:>9} {:>6} {:>9} {:>9} {:>8} {:>10} {:>10} {:>10} {:>9} {:>10} {:>8} {:>10} {:>8}",
        "c_W/B",
        "t (ms)",
        "steps",
        "jet l0",
        "peak Cp",
        "vs exact",
        "x_pk/c_W",
        "x_pk/c_wet",
        "x_pk/(Vt)",
        "F/rV^3t",
        "vs MLM",
        "vs Wagn.",
        "raw Cp",
        "asym."
    );
    let mut ij = Vec::new();
    for i in inst {
        if i.steps == 0 {
            let _ = writeln!(
                t,
                "  {:>6.2} {:>9.3}   not reached: the run ends at {:.5} s, before this instant",
                i.fraction,
                1e3 * i.t,
                s.time
            );
            ij.push(
                json!({"wetted_fraction": i.fraction, "t_s": i.t, "steps": 0, "reached": false}),
            );
            continue;
        }
        let c_w = r.wagner.half_width(i.t);
        // Wagner's jet-root thickness c tan^2(beta)/(2 pi).
        let jet = c_w * tb * tb / (2.0 * std::f64::consts::PI) / l0;
        let dex = r.exact_peak.map(|e| pct(i.peak_cp, e));
        let _ = writeln!(
            t,
            "  {:>6.2} {:>9.3} {:>6} {:>9.2} {:>9.2} {:>8} {:>10.3} {:>10.3} {:>10.3} {:>9.2} {:>9.1}% {:>7.1}% {:>10.2} {:>7.1}%",
            i.fraction,
            1e3 * i.t,
            i.steps,
            jet,
            i.peak_cp,
            dex.map(|d| format!("{d:+.1}%")).unwrap_or_else(|| "n/a".into()),
            i.peak_over_wagner,
            i.peak_over_wetted,
            i.peak_xi,
            i.force_coefficient,
            pct(i.force_coefficient, r.mlm_force),
            pct(i.force_coefficient, r.wagner_force),
            i.raw_peak_cp,
            100.0 * i.asymmetry
        );
        ij.push(json!({
            "wetted_fraction": i.fraction, "t_s": i.t, "steps": i.steps, "jet_root_thickness_l0": jet,
            "peak_cp": i.peak_cp, "peak_cp_deviation_from_exact_percent": dex,
            "peak_x_over_wagner_half_width": i.peak_over_wagner, "peak_x_over_measured_half_width": num(i.peak_over_wetted),
            "peak_x_over_vt": i.peak_xi, "measured_half_width_over_vt": i.wetted_xi,
            "force_coefficient": num(i.force_coefficient),
            "force_deviation_from_mlm_percent": pct(i.force_coefficient, r.mlm_force),
            "force_deviation_from_wagner_percent": pct(i.force_coefficient, r.wagner_force),
            "raw_peak_cp": i.raw_peak_cp, "asymmetry": i.asymmetry,
            "bins": i.bins.iter().map(|b| json!([b.0, b.1, b.2])).collect::<Vec<_>>(),
        }));
    }
    let conf = inst.iter().map(|i| i.fraction).fold(0.0, f64::max);
    let (fm, fsd) = wedge::mean_force_coefficient(run, FORCE_FROM, conf);
    if !fm.is_finite() || inst.iter().all(|i| i.steps == 0) {
        let _ = writeln!(t, "  F/(rho V^3 t): the run ends before Wagner's wetted half-width reaches {FORCE_FROM} of the wedge's: not compared");
    } else {
        let _ = writeln!(
        t,
        "  F/(rho V^3 t) over c_W = {FORCE_FROM} B to {conf} B (self-similar: one coefficient, averaged over every step): {fm:.2} (step-to-step spread {fsd:.2}); modified Logvinovich {:.2} ({:+.1} %), Wagner {:.2} ({:+.1} %)",
        r.mlm_force,
        pct(fm, r.mlm_force),
        r.wagner_force,
        pct(fm, r.wagner_force)
    );
    }
    let conf_v = wedge::confinement(c, conf * b);
    let _ = writeln!(
        t,
        "  x: horizontal from the keel; c_W = pi V t/(2 tan beta) (Wagner's wetted half-width); c_wet: the outermost bin above {:.0} % of the peak; jet l0: Wagner's jet-root thickness c_W tan^2(beta)/(2 pi) in l0; Cp averaged over +-{:.0} % of t in x/(V t), bins {bin_l0} l0 wide; raw Cp: one step, no averaging; asym.: largest left-right difference over the peak",
        100.0 * wedge::WETTED_FRACTION,
        100.0 * run.windows.first().map(|w| w.a).unwrap_or(0.0)
    );
    if let Some(cv) = conf_v {
        let _ = writeln!(
            t,
            "  tank confinement at the last instant (linear theory: a flat plate of half-width c_W in this tank against the half-space): added mass {:+.1} %",
            100.0 * cv
        );
    }
    let summary = json!({
        "case": name, "kind": "wedge", "deadrise_deg": c.deadrise_deg, "velocity_m_s": v, "l0_m": l0,
        "half_width_m": b, "face_particles": c.face_particles, "layers": c.layers,
        "gravity_m_s2": [c.config.physics.gx, c.config.physics.gy],
        "particles": s.counts.total(), "steps": s.steps, "time_s": s.time, "wall_s": s.wall_seconds,
        "contact_time_s": run.contact_time,
        "unconverged_ppe_solves": s.unconverged, "fluid_particles_out_of_domain": s.out_of_domain,
        "fluid_lost_warning": s.fluid_lost,
        "health": crate::report::health_json(&s.health),
        "run_id": crate::run_id(),
        "references": {
            "exact_peak_cp": r.exact_peak, "exact_source": EXACT_SOURCE,
            "wagner_peak_cp": r.wagner_peak.0, "wagner_peak_x_over_c": r.wagner_peak.1,
            "wagner_force_coefficient": r.wagner_force, "mlm_force_coefficient": r.mlm_force,
        },
        "tank_confinement_added_mass": conf_v,
        "force_coefficient_mean": {"from_wetted_fraction": FORCE_FROM, "to_wetted_fraction": conf, "mean": fm, "spread": fsd,
            "deviation_from_mlm_percent": pct(fm, r.mlm_force), "deviation_from_wagner_percent": pct(fm, r.wagner_force)},
        "instants": ij,
    });
    (t, summary)
}

/// The distribution figure: Cp against `x / c_W` at each instant, over
/// Wagner's composite, with the exact peak marked.
pub fn distribution_svg(
    name: &str,
    inst: &[Instant],
    r: &References,
) -> Result<String, HarnessError> {
    let tb = r.wagner.tan_beta;
    let mut series: Vec<(String, Style, Vec<(f64, f64)>)> = Vec::new();
    let q = r.wagner.dynamic_pressure();
    let wag: Vec<(f64, f64)> = (0..=600)
        .map(|k| {
            let x = 1.15 * k as f64 / 600.0;
            (x, r.wagner.composite(x, 1.0) / q)
        })
        .filter(|p| p.1.is_finite())
        .collect();
    series.push((
        "Wagner (1932), composite (outer + jet-root inner)".into(),
        Style::Line,
        wag,
    ));
    if let Some(e) = r.exact_peak {
        series.push((
            format!("exact similarity peak Cp {e:.2} (its position not tabulated here)"),
            Style::Line,
            vec![(0.6, e), (1.15, e)],
        ));
    }
    for i in inst {
        series.push((
            format!("MPS at c_W = {:.2} B (t = {:.2} ms)", i.fraction, 1e3 * i.t),
            Style::Points,
            i.bins
                .iter()
                .map(|b| (b.0 * 2.0 * tb / std::f64::consts::PI, b.1))
                .filter(|p| p.0 <= 1.4)
                .collect(),
        ));
    }
    plot::xy_plot(
        &format!("{name}: pressure along the wedge, Cp = p/(0.5 rho V^2) against x/c_W"),
        "x / c_W, c_W = pi V t / (2 tan beta) (Wagner's wetted half-width)",
        "Cp",
        &series,
        true,
    )
}

/// The force figure: `F / (rho V^3 t)` against time, with Wagner's and the
/// modified Logvinovich model's values.
pub fn force_svg(name: &str, run: &WedgeRun, r: &References) -> Result<String, HarnessError> {
    let f = force_series(run);
    let t1 = f.last().map(|p| p.0).unwrap_or(1.0) * 1e3;
    plot::xy_plot(
        &format!("{name}: vertical force coefficient F/(rho V^3 t)"),
        "t since the keel's contact (ms)",
        "F / (rho V^3 t)",
        &[
            (
                "MPS".into(),
                Style::Line,
                f.iter().map(|p| (1e3 * p.0, p.1)).collect(),
            ),
            (
                format!("Wagner (1932): pi^3/(4 tan^2 beta) = {:.2}", r.wagner_force),
                Style::Line,
                vec![(0.0, r.wagner_force), (t1, r.wagner_force)],
            ),
            (
                format!("modified Logvinovich model: {:.2}", r.mlm_force),
                Style::Line,
                vec![(0.0, r.mlm_force), (t1, r.mlm_force)],
            ),
        ],
        true,
    )
}

pub fn history_csv(run: &WedgeRun) -> String {
    let w = Wagner::of(&run.case);
    let (rho, v, q) = (w.rho, w.v, w.dynamic_pressure());
    let mut o = crate::output::csv_run_line()
        + "time_s,t_since_contact_s,dt_s,force_y_n_m,force_x_n_m,force_coefficient,p_max_pa,cp_max,x_max_m\n";
    for h in &run.history {
        let t = h.time - run.contact_time;
        let k = if t > 0.0 {
            h.fy / (rho * v * v * v * t)
        } else {
            f64::NAN
        };
        let _ = writeln!(
            o,
            "{},{t},{},{},{},{k},{},{},{}",
            h.time,
            h.dt,
            h.fy,
            h.fx,
            h.p_max,
            h.p_max / q,
            h.x_max
        );
    }
    o
}

pub fn distribution_csv(inst: &[Instant], tb: f64) -> String {
    let mut o = crate::output::csv_run_line()
        + "wetted_fraction,t_s,x_over_vt,x_over_wagner_half_width,cp,samples\n";
    for i in inst {
        for b in &i.bins {
            let _ = writeln!(
                o,
                "{},{},{},{},{},{}",
                i.fraction,
                i.t,
                b.0,
                b.0 * 2.0 * tb / std::f64::consts::PI,
                b.1,
                b.2
            );
        }
    }
    o
}
