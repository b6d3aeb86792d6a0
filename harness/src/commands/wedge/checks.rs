//! The wedge in `harness validate` (peak and force against the references)
//! and `harness converge wedge` (spacing and step).

use super::*;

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
