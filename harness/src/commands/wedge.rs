//! `harness wedge <deadrise>` (and `harness run cases/wedge.toml`): the
//! wedge benchmark, its report beside the references of
//! [`crate::analysis::wedge`], its files and figures; and the wedge's
//! section of `harness validate`.

use crate::analysis::converge::{scale_wedge, Variant};
use crate::analysis::wedge::{
    self, exact_peak_cp, force_series, instants, mlm_force_coefficient, Instant, Wagner,
    EXACT_SOURCE,
};
use crate::casefile::{check_wedge_case, core_error, WedgeFile, WedgeSpec};
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::output::snapshot::{panel_svg, Shown};
use crate::output::{prepare_parent, staged, write_file};
use crate::report::{num, pretty};
use crate::run::job::shown;
use crate::run::time_loop::Snapshots;
use crate::run::wedge::{build_check, run_wedge, WedgeRun};
use mps_core::cases::WedgeCase;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

/// Tolerance of the wedge's peak Cp and force coefficient against their
/// references (the exact similarity peak; the modified Logvinovich force).
pub const WEDGE_TOLERANCE: f64 = 0.10;

/// The force coefficient is averaged from the step at which Wagner's
/// wetted half-width is this fraction of the wedge's (earlier the keel's
/// first few particle spacings dominate) to the last instant.
pub const FORCE_FROM: f64 = 0.3;

/// The case at `deadrise` (degrees) of `spec`, checked and built once (a
/// builder's error, e.g. a wedge wider than the tank, names the file's key
/// and exits 2 before anything is written).
pub fn checked_case(
    spec: &WedgeSpec,
    deadrise: f32,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    checked(spec, spec.file.case_at(deadrise), from_cli, name)
}

/// [`checked_case`] of a given case of `spec`'s file.
pub fn checked(
    spec: &WedgeSpec,
    case: WedgeCase,
    from_cli: bool,
    name: &str,
) -> Result<WedgeCase, HarnessError> {
    check_wedge_case(spec, &case, from_cli)?;
    build_check(case, name)?.map_err(|e| core_error(&spec.path, &spec.text, "wedge", &e, None))?;
    Ok(case)
}

/// The analysis instants `(fraction, t since contact)` of a case.
pub fn instants_of(file: &WedgeFile, case: &WedgeCase) -> Vec<(f64, f64)> {
    let t0 = WedgeFile::contact_time(case);
    file.analysis
        .instants_wetted_fraction
        .iter()
        .map(|&f| (f, WedgeFile::time_at(case, f) - t0))
        .collect()
}

/// Runs `case` to `end` with the file's analysis (and snapshots).
pub fn run_case_of(
    cli: &Cli,
    file: &WedgeFile,
    case: WedgeCase,
    end: f64,
    name: &str,
    snaps: Option<Snapshots>,
) -> Result<WedgeRun, HarnessError> {
    let inst = instants_of(file, &case);
    let a = file.analysis.average_fraction;
    let contact = WedgeFile::contact_time(&case);
    crate::run::pool::run_single(
        name,
        end,
        crate::output::progress::Mode::detect(cli.quiet),
        move |slot, n| run_wedge(case, contact, &inst, a, end, n, slot, snaps.as_ref()),
    )
}

/// The references of a case, for the report and the figures.
pub struct References {
    /// Wagner's solution.
    pub wagner: Wagner,
    /// Wagner's composite peak Cp and its position over the wetted half-width.
    pub wagner_peak: (f64, f64),
    /// Wagner's force coefficient.
    pub wagner_force: f64,
    /// The modified Logvinovich force coefficient.
    pub mlm_force: f64,
    /// The exact similarity peak, if tabulated at this angle.
    pub exact_peak: Option<f64>,
}

/// The references at the case's deadrise.
pub fn references(case: &WedgeCase) -> References {
    let tb = (case.deadrise_deg as f64).to_radians().tan();
    let wagner = Wagner {
        rho: case.config.rho as f64,
        v: case.velocity as f64,
        tan_beta: tb,
    };
    References {
        wagner,
        wagner_peak: wagner.peak(),
        wagner_force: wagner.force_coefficient(),
        mlm_force: mlm_force_coefficient(tb),
        exact_peak: exact_peak_cp(case.deadrise_deg as f64),
    }
}

fn pct(v: f64, r: f64) -> f64 {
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
    let l0 = c.config.l0 as f64;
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
        c.config.gx,
        c.config.gy
    );
    let s = &run.stats;
    let _ = writeln!(
        t,
        "  {} particles; simulated {:.5} s in {} steps ({:.1} s wall); PPE: {} unconverged solve(s), at most {} iterations; {} fluid particle(s) left the domain; keel contact at {:.5} s",
        s.counts.total(),
        s.time,
        s.steps,
        s.wall_seconds,
        s.unconverged,
        s.max_iterations,
        s.out_of_domain,
        run.contact_time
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
        "gravity_m_s2": [c.config.gx, c.config.gy],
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
    let q = 0.5 * r.wagner.rho * r.wagner.v * r.wagner.v;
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

fn history_csv(run: &WedgeRun) -> String {
    let c = &run.case;
    let (rho, v) = (c.config.rho as f64, c.velocity as f64);
    let q = 0.5 * rho * v * v;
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

fn distribution_csv(inst: &[Instant], tb: f64) -> String {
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

/// `harness wedge <deadrise>` / `harness run cases/wedge.toml`.
pub fn wedge_command(
    cli: &Cli,
    spec: &WedgeSpec,
    deadrise: f32,
    from_cli: bool,
) -> Result<(), HarnessError> {
    let name = format!("wedge_{}deg", crate::cli::angle_label(deadrise));
    let case = checked_case(spec, deadrise, from_cli, &name)?;
    let st = cli.settings(spec.file.settings(&case));
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&name));
    prepare_parent(&out, crate::output::claim::Purpose::Case)?;
    say!(
        "harness: wedge from {} -> {}: {} particles, end time {:.5} s (Wagner's wetted half-width {:.2} of the wedge's)",
        shown(&spec.path),
        shown(&out),
        case.need().total(),
        st.end_time,
        spec.file.analysis.end_wetted_fraction
    );
    let r = references(&case);
    let bin = spec.file.analysis.bin_l0;
    let file = spec.file.clone();
    let (text, files) = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        let run = run_case_of(cli, &file, case, st.end_time, &name, Some(snaps))?;
        let inst = instants(&run, bin);
        let (text, summary) = wedge_report(&name, &run, &inst, &r, bin);
        let tb = r.wagner.tan_beta;
        write_file(&dir.join("wedge.csv"), history_csv(&run).as_bytes())?;
        write_file(
            &dir.join("distribution.csv"),
            distribution_csv(&inst, tb).as_bytes(),
        )?;
        write_file(
            &dir.join("distribution.svg"),
            distribution_svg(&name, &inst, &r)?.as_bytes(),
        )?;
        write_file(
            &dir.join("force.svg"),
            force_svg(&name, &run, &r)?.as_bytes(),
        )?;
        write_file(&dir.join("summary.json"), pretty(&summary).as_bytes())?;
        std::fs::create_dir_all(dir.join("snapshots"))
            .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
        let shown_frames: Vec<Shown> = run
            .frames
            .frames
            .iter()
            .map(|f| Shown {
                frame: f,
                caption: format!(
                    "t = {:.2} ms after the keel's contact",
                    1e3 * (f.time as f64 - run.contact_time)
                ),
            })
            .collect();
        let top = inst.iter().map(|i| i.peak_cp).fold(0.0, f64::max)
            * 0.5
            * r.wagner.rho
            * r.wagner.v
            * r.wagner.v;
        write_file(
            &dir.join("snapshots").join("entry.svg"),
            panel_svg(
                &format!("{name}: the wedge at the analysis instants"),
                &shown_frames,
                top as f32,
            )
            .as_bytes(),
        )?;
        Ok((
            text,
            [
                "wedge.csv",
                "distribution.csv",
                "distribution.svg",
                "force.svg",
                "summary.json",
                "particles.pvd",
                "snapshots/entry.svg",
            ],
        ))
    })?;
    say!("\n{}", text.trim_end());
    say!(
        "  outputs: {}",
        files
            .iter()
            .map(|f| shown(&out.join(f)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

/// Deadrise angles of `harness validate`'s wedge benchmark (degrees).
pub const VALIDATE_DEADRISE: [f32; 2] = [30.0, 20.0];

/// The wedge's section of `harness validate`: for each run, its peak Cp
/// at each instant against the exact similarity solution and its force
/// coefficient against the modified Logvinovich model (Wagner's beside
/// both), within [`WEDGE_TOLERANCE`]; figures `wedge_<deg>_distribution.svg`
/// and `wedge_<deg>_force.svg`.
pub fn validate_section(
    runs: &[WedgeRun],
    bin_l0: f64,
    put: &dyn Fn(&str, String) -> Result<(), HarnessError>,
) -> Result<(String, String), HarnessError> {
    let mut sum = String::new();
    let mut body = String::new();
    for run in runs {
        let c = &run.case;
        let name = format!("wedge_{}deg", crate::cli::angle_label(c.deadrise_deg));
        let inst = instants(run, bin_l0);
        let r = references(c);
        let (text, _) = wedge_report(&name, run, &inst, &r, bin_l0);
        put(
            &format!("{name}_distribution.svg"),
            distribution_svg(&name, &inst, &r)?,
        )?;
        put(&format!("{name}_force.svg"), force_svg(&name, run, &r)?)?;
        let pk: Vec<String> = inst
            .iter()
            .map(|i| match r.exact_peak {
                Some(e) => format!(
                    "{:.2} ({:+.1} %) at c_W = {:.1} B",
                    i.peak_cp,
                    pct(i.peak_cp, e),
                    i.fraction
                ),
                None => format!("{:.2} at c_W = {:.1} B", i.peak_cp, i.fraction),
            })
            .collect();
        let pk_ok = r.exact_peak.is_some_and(|e| {
            inst.iter()
                .all(|i| (i.peak_cp - e).abs() <= WEDGE_TOLERANCE * e)
        });
        let _ = writeln!(
            sum,
            "| wedge {} deg peak Cp vs the exact similarity solution | {} | exact {} within {:.0} % | {} |",
            c.deadrise_deg,
            pk.join(", "),
            r.exact_peak.map(|e| format!("{e:.2}")).unwrap_or_else(|| "n/a".into()),
            100.0 * WEDGE_TOLERANCE,
            if pk_ok { "PASS" } else { "FAIL" }
        );
        let last = inst.iter().map(|i| i.fraction).fold(0.0, f64::max);
        let (fm, fsd) = wedge::mean_force_coefficient(run, FORCE_FROM, last);
        let fk = [format!(
            "{fm:.2} ({:+.1} %; mean over c_W = {FORCE_FROM}-{last} B, step-to-step spread {fsd:.2})",
            pct(fm, r.mlm_force)
        )];
        let f_ok = (fm - r.mlm_force).abs() <= WEDGE_TOLERANCE * r.mlm_force;
        let _ = writeln!(
            sum,
            "| wedge {} deg F/(rho V^3 t) vs the modified Logvinovich model | {} | {:.2} within {:.0} % (Wagner {:.2}) | {} |",
            c.deadrise_deg,
            fk.join(", "),
            r.mlm_force,
            100.0 * WEDGE_TOLERANCE,
            r.wagner_force,
            if f_ok { "PASS" } else { "FAIL" }
        );
        let _ = writeln!(
            body,
            "## Wedge at {} deg against the similarity solution ({}, {})\n\nA symmetric wedge entering calm water at a constant speed, no gravity (`cases/wedge.toml`, `harness wedge {}deg`): the flow is self-similar, so Cp along the wedge against `x/(V t)` and `F/(rho V^3 t)` do not change in time while the jet root is on the faces. Peak Cp against the exact similarity solution ({EXACT_SOURCE}); the peak's position and the force have no exact value here (Zhao & Faltinsen 1993 tabulate them, not openly): the position is reported against Wagner's wetted half-width and the measured one, the force against the modified Logvinovich model (Korobkin 2004, derived in `harness::analysis::wedge`) and Wagner's `pi^3/(4 tan^2 beta)`. Tolerance {:.0} %.\n\n```text\n{}```\n\n![distribution](./{name}_distribution.svg)\n\n![force](./{name}_force.svg)\n",
            c.deadrise_deg,
            if pk_ok { "peak PASS" } else { "peak FAIL" },
            if f_ok { "force PASS" } else { "force FAIL" },
            crate::cli::angle_label(c.deadrise_deg),
            100.0 * WEDGE_TOLERANCE,
            text
        );
    }
    Ok((sum, body))
}

/// The study ([`crate::analysis::converge::Variant`]: `factor` refines
/// `l0`): three resolutions, coarser than the case file's (which is the
/// finest this machine holds, see `cases/wedge.toml`), and the case file's
/// resolution at half the step.
pub const WEDGE_VARIANTS: [Variant; 4] = [
    Variant {
        label: "2 l0",
        factor: 0.5,
        courant_div: 1.0,
    },
    Variant {
        label: "sqrt2 l0",
        factor: std::f64::consts::FRAC_1_SQRT_2,
        courant_div: 1.0,
    },
    Variant {
        label: "l0",
        factor: 1.0,
        courant_div: 1.0,
    },
    Variant {
        label: "l0, C/2",
        factor: 1.0,
        courant_div: 2.0,
    },
];

/// `harness converge wedge [--angle A]`: the four runs of
/// [`WEDGE_VARIANTS`], their peak Cp, its position and the force coefficient
/// at each instant, and the change from run to run.
pub fn converge_wedge(cli: &Cli, cases: &Path, deadrise: Option<f32>) -> Result<(), HarnessError> {
    use crate::output::progress::{hms, Mode};
    use crate::run::pool::{run_tasks, Task};
    let spec = crate::casefile::wedge_file(&cases.join("wedge.toml"))?;
    let d = deadrise.unwrap_or(spec.file.wedge.deadrise_deg);
    let label = crate::cli::angle_label(d);
    let mut tasks: Vec<Task<(Variant, f64, usize, WedgeRun)>> = Vec::new();
    let mut lines = Vec::new();
    let file = &spec.file;
    for v in WEDGE_VARIANTS {
        let case = scale_wedge(&file.case_at(d), &v, file.wedge.half_width_m);
        let name = format!(
            "wedge_{label}deg_{}",
            v.label.replace(' ', "").replace(',', "_").replace('/', "")
        );
        let case = checked(&spec, case, deadrise.is_some(), &name)?;
        let end = cli.end_time.unwrap_or(file.settings(&case).end_time);
        lines.push(format!(
            "  {:<9} l0 = {:.4} mm, fluid {} x {}, tank {} wide, C = {}, C_b = {}: {} particles",
            v.label,
            1e3 * case.config.l0,
            case.fluid_nx,
            case.fluid_ny,
            case.tank.inner_width,
            case.config.courant,
            case.config.body_courant,
            case.need().total()
        ));
        let inst = instants_of(file, &case);
        let a = file.analysis.average_fraction;
        let contact = WedgeFile::contact_time(&case);
        let n2 = name.clone();
        let cost = case.need().total() as f64 * v.courant_div * v.factor;
        let l0 = case.config.l0 as f64;
        let np = case.need().total() as usize;
        tasks.push(Task {
            name,
            end_time: end,
            cost,
            run: Box::new(move |slot| {
                run_wedge(case, contact, &inst, a, end, &n2, slot, None).map(|r| (v, l0, np, r))
            }),
        });
    }
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("converge_wedge_{label}deg")));
    crate::output::prepare_dir(
        &out,
        "output directory",
        crate::output::claim::Purpose::Converge,
    )?;
    say!(
        "harness: converge wedge, deadrise {d} deg: {} runs, {} at a time",
        tasks.len(),
        cli.threads().min(tasks.len())
    );
    for l in &lines {
        say!("{l}");
    }
    let t0 = std::time::Instant::now();
    let results = run_tasks(tasks, cli.threads(), Mode::detect(cli.quiet));
    let mut rows = Vec::new();
    for r in results {
        rows.push(r?);
    }
    let total = t0.elapsed().as_secs_f64();
    let bin = spec.file.analysis.bin_l0;
    let refs = references(&rows[0].3.case);
    let mut md = format!(
        "Wedge at {d} deg: convergence in l0 and in the step (`harness converge wedge --angle {d}`, total {}). References: exact peak Cp {}, Wagner composite peak {:.2} at x/c_W = {:.3}; F/(rho V^3 t): modified Logvinovich {:.2}, Wagner {:.2}.\n\n| run | l0 (mm) | particles | steps | wall (s) |",
        hms(total),
        refs.exact_peak.map(|e| format!("{e:.2}")).unwrap_or_else(|| "n/a".into()),
        refs.wagner_peak.0,
        refs.wagner_peak.1,
        refs.mlm_force,
        refs.wagner_force
    );
    let inst0 = instants(&rows[0].3, bin);
    for i in &inst0 {
        let _ = write!(
            md,
            " peak Cp, x_pk/c_W, F/(rho V^3 t) at c_W = {:.1} B |",
            i.fraction
        );
    }
    md.push_str("\n| --- | ---: | ---: | ---: | ---: |");
    for _ in &inst0 {
        md.push_str(" --- |");
    }
    md.push('\n');
    let mut csv = String::from("run,l0_m,courant,particles,steps,wall_s,wetted_fraction,peak_cp,peak_x_over_wagner,force_coefficient\n");
    let mut js = Vec::new();
    let mut prev: Option<Vec<Instant>> = None;
    for (v, l0, np, run) in &rows {
        let inst = instants(run, bin);
        let _ = write!(
            md,
            "| {} | {:.4} | {np} | {} | {:.1} |",
            v.label,
            1e3 * l0,
            run.stats.steps,
            run.stats.wall_seconds
        );
        for (k, i) in inst.iter().enumerate() {
            let ch = prev
                .as_ref()
                .and_then(|p| p.get(k))
                .map(|p| {
                    format!(
                        " ({:+.1} %, {:+.1} %)",
                        pct(i.peak_cp, p.peak_cp),
                        pct(i.force_coefficient, p.force_coefficient)
                    )
                })
                .unwrap_or_default();
            let _ = write!(
                md,
                " {:.2}, {:.3}, {:.2}{ch} |",
                i.peak_cp, i.peak_over_wagner, i.force_coefficient
            );
            let _ = writeln!(
                csv,
                "{},{l0},{},{np},{},{},{},{},{},{}",
                v.label,
                run.case.config.courant,
                run.stats.steps,
                run.stats.wall_seconds,
                i.fraction,
                i.peak_cp,
                i.peak_over_wagner,
                i.force_coefficient
            );
            js.push(json!({"run": v.label, "l0_m": l0, "courant": run.case.config.courant, "particles": np, "steps": run.stats.steps, "wall_s": run.stats.wall_seconds,
                "wetted_fraction": i.fraction, "peak_cp": i.peak_cp, "peak_x_over_wagner": i.peak_over_wagner, "force_coefficient": num(i.force_coefficient)}));
        }
        md.push('\n');
        prev = Some(inst);
    }
    md.push_str("\nIn brackets: the change of peak Cp and force from the row above (the last row: halving the step at l0).\n");
    write_file(&out.join("converge.md"), md.as_bytes())?;
    write_file(&out.join("converge.csv"), csv.as_bytes())?;
    write_file(
        &out.join("summary.json"),
        pretty(&json!({"converge": "wedge", "deadrise_deg": d, "rows": js, "total_wall_s": total}))
            .as_bytes(),
    )?;
    say!("\n{}", md.trim_end());
    say!(
        "  outputs: {}, {}, {}",
        shown(&out.join("converge.md")),
        shown(&out.join("converge.csv")),
        shown(&out.join("summary.json"))
    );
    Ok(())
}
