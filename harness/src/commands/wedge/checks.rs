//! `harness converge wedge` (spacing and step).

use super::*;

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
            1e3 * case.config.kernel.l0,
            case.fluid_nx,
            case.fluid_ny,
            case.tank.inner_width,
            case.config.time.courant,
            case.config.time.body_courant,
            case.need().total()
        ));
        let inst = instants_of(file, &case);
        let a = file.analysis.average_fraction;
        let contact = WedgeFile::contact_time(&case);
        let cost = case.need().total() as f64 * v.courant_div * v.factor;
        let l0 = case.config.kernel.l0 as f64;
        let np = case.need().total() as usize;
        tasks.push(Task::named(name, end, cost, move |slot, name| {
            run_wedge(case, contact, &inst, a, end, name, slot, None).map(|r| (v, l0, np, r))
        }));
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
                run.case.config.time.courant,
                run.stats.steps,
                run.stats.wall_seconds,
                i.fraction,
                i.peak_cp,
                i.peak_over_wagner,
                i.force_coefficient
            );
            js.push(json!({"run": v.label, "l0_m": l0, "courant": run.case.config.time.courant, "particles": np, "steps": run.stats.steps, "wall_s": run.stats.wall_seconds,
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
    say_outputs(&out, &["converge.md", "converge.csv", "summary.json"]);
    Ok(())
}
