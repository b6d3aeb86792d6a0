//! `harness dambreak`: the dam break against Martin & Moyce's front, its
//! text and figures (also a section of `harness validate`).

use super::*;

/// Loads a dam-break case file.
pub fn dam_break_file(path: &Path) -> Result<DamBreakSpec, HarnessError> {
    match casefile::load_kind(path, "dambreak")? {
        CaseSpec::DamBreak(s) => Ok(s),
        _ => Err(HarnessError::input(format!(
            "{}: case.kind: expected `dambreak`",
            path.display()
        ))),
    }
}

pub(super) fn rule_of(spec: &DamBreakSpec) -> FrontRule {
    FrontRule {
        band_l0: spec.file.analysis.front_band_l0,
        offset_l0: spec.file.analysis.front_offset_l0,
    }
}

pub(super) fn t_of(run: &DamBreakRun, t: f64) -> f64 {
    t * (2.0 * run.g / run.a).sqrt()
}

/// Martin & Moyce's column width, 2.25 in (m): the scale of their gate delay.
pub(super) const MARTIN_MOYCE_A: f64 = 2.25 * 0.0254;

/// "; R % with the data D late in T (M ms)": the best-fitting gate delay of
/// the data ([`front_delay`]), or nothing if none fits.
pub(super) fn delay_phrase(run: &DamBreakRun, data: &[(f64, f64)], t_max: f64) -> String {
    match front_delay(&run.nondimensional(), data, t_max, DAM_BREAK_MAX_DELAY) {
        Some((dl, d)) => format!(
            "; {:.1} % with the data {:.3} late in T ({:.1} ms for the 2.25 in column)",
            d.rms_relative_percent,
            dl,
            1000.0 * dl / (2.0 * run.g / MARTIN_MOYCE_A).sqrt()
        ),
        None => String::new(),
    }
}

/// The dam-break report (text) and its figure.
pub(super) fn dam_break_text(
    run: &DamBreakRun,
    dev: &Option<FrontDeviation>,
    delay: &str,
    t_max: f64,
) -> String {
    let c = &run.case;
    let l0 = c.config.l0 as f64;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "dam break: a = {:.4} m ({} x {} fluid particles at l0 = {:.4} mm), tank {:.4} m long; simulated {:.4} s (T = {:.3}) in {} steps ({:.1} s wall)",
        run.a,
        c.width,
        2 * c.width,
        l0 * 1e3,
        run.a * c.tank_widths as f64,
        run.stats.time,
        t_of(run, run.stats.time as f64),
        run.stats.steps,
        run.stats.wall_seconds
    );
    let _ = writeln!(
        o,
        "  front z: largest x of active fluid particles with y < {} l0 above the floor's wall layer, plus {} l0 (x = 0: first fluid column); Z = z/a, T = t sqrt(2g/a)",
        run.rule.band_l0, run.rule.offset_l0
    );
    let _ = writeln!(o, "  PPE: {} unconverged solve(s), at most {} iterations; {} fluid particle(s) left the domain", run.stats.unconverged, run.stats.max_iterations, run.stats.out_of_domain);
    let nd = run.nondimensional();
    let mut zs = String::new();
    for t in [1.0, 2.0, 2.5, 3.0] {
        if let Some(z) = crate::analysis::dam_break::interpolate(&nd, t) {
            let _ = write!(zs, " Z({t}) = {z:.3};");
        }
    }
    let _ = writeln!(o, "  MPS:{}", zs.trim_end_matches(';'));
    match dev {
        Some(d) => {
            let _ = writeln!(o, "      T   Z Martin & Moyce   Z MPS   deviation");
            for p in &d.points {
                let _ = writeln!(
                    o,
                    "  {:>5.3}   {:>14.3}   {:>5.3}   {:>+8.1}%",
                    p.0,
                    p.1,
                    p.2,
                    100.0 * (p.2 - p.1) / p.1
                );
            }
            let _ = writeln!(
                o,
                "  RMS deviation over the {} data point(s) with T <= {t_max}: {:.1} % relative, {:.3} absolute (in Z); mean {:+.1} % (MPS ahead when > 0){}",
                d.points.len(),
                d.rms_relative_percent,
                d.rms_absolute,
                d.mean_relative_percent,
                delay
            );
        }
        None => {
            let _ = writeln!(o, "  no data point with T <= {t_max} is inside the simulated range: no deviation computed");
        }
    }
    o
}

pub(super) fn dam_break_svg(
    run: &DamBreakRun,
    data: &[(f64, f64)],
) -> Result<String, HarnessError> {
    let nd = run.nondimensional();
    let tmax = nd.last().map(|p| p.0).unwrap_or(1.0);
    let shown: Vec<(f64, f64)> = data.iter().copied().filter(|p| p.0 <= tmax + 0.5).collect();
    plot::xy_plot(
        &format!(
            "Dam break: surge front, MPS (a = {:.3} m, l0 = {:.3} mm) and Martin & Moyce (1952)",
            run.a,
            run.case.config.l0 * 1e3
        ),
        "T = t sqrt(2g/a)",
        "Z = z/a",
        &[
            ("MPS".to_string(), Style::Line, nd),
            (
                "Martin & Moyce (1952), n^2 = 2 (via pysph)".to_string(),
                Style::Points,
                shown,
            ),
        ],
        true,
    )
}

/// `harness dambreak` / `harness run cases/dambreak.toml`.
pub fn dam_break_command(
    cli: &Cli,
    cases: &Path,
    spec: &DamBreakSpec,
    name: &str,
) -> Result<(), HarnessError> {
    let st = cli.settings(spec.settings);
    let data = load_martin_moyce(&cases.join("reference"))?;
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(name));
    prepare_parent(&out, crate::output::claim::Purpose::Case)?;
    let (case, rule, end) = (spec.case, rule_of(spec), st.end_time);
    say!(
        "harness: dam break from {} -> {}",
        shown(&spec.path),
        shown(&out)
    );
    // Written in a staging folder, moved to `out` once complete.
    let text = staged(&out, crate::output::claim::Purpose::Case, |dir| {
        let snaps = Snapshots {
            dir: dir.to_path_buf(),
            interval: st.output_interval,
        };
        // Frames at the times of (up to) six of the Martin & Moyce points
        // within the run, for the snapshot panel.
        let k = (2.0 * (-case.config.gy) as f64 / case.a() as f64).sqrt();
        let times: Vec<f64> = data.iter().map(|p| p.0 / k).filter(|&t| t <= end).collect();
        let picked: Vec<f64> = (0..DAM_PANEL.min(times.len()))
            .map(|j| times[j * (times.len() - 1) / (DAM_PANEL.min(times.len()) - 1).max(1)])
            .collect();
        let frames = FrameLog::new(0.0, picked.clone());
        let run = one(cli, name, end, move |slot, n| {
            run_dam_break(case, rule, end, n, slot, Some(&snaps), frames)
        })?;
        let fig = dam_break_figure(name, &run, k, &picked)?;
        std::fs::create_dir_all(dir.join("snapshots"))
            .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
        write_file(&dir.join("snapshots").join("front.svg"), fig.as_bytes())?;
        let t_max = spec.file.analysis.compare_t_max;
        let dev = front_deviation(&run.nondimensional(), &data, t_max);
        let text = dam_break_text(&run, &dev, &delay_phrase(&run, &data, t_max), t_max);
        write_file(&dir.join("front.csv"), dam_break_csv(&run).as_bytes())?;
        write_file(
            &dir.join("front.svg"),
            dam_break_svg(&run, &data)?.as_bytes(),
        )?;
        let summary = json!({
            "case": name, "case_file": shown(&spec.path), "a_m": run.a, "l0_m": case.config.l0,
            "particles": run.stats.counts.total(), "steps": run.stats.steps, "time_s": run.stats.time, "wall_s": run.stats.wall_seconds,
            "fluid_particles_out_of_domain": run.stats.out_of_domain, "fluid_lost_warning": run.stats.fluid_lost,
            "compare_t_max": t_max,
            "rms_relative_percent": dev.as_ref().map(|d| d.rms_relative_percent),
            "rms_absolute": dev.as_ref().map(|d| d.rms_absolute),
            "mean_relative_percent": dev.as_ref().map(|d| d.mean_relative_percent),
            "points": dev.as_ref().map(|d| d.points.iter().map(|p| json!({"T": p.0, "Z_data": p.1, "Z_mps": p.2})).collect::<Vec<_>>()),
        });
        write_file(&dir.join("summary.json"), pretty(&summary).as_bytes())?;
        Ok(text)
    })?;
    say!("\n{}", text.trim_end());
    say!(
        "  outputs: {}, {}, {}, {}",
        shown(&out.join("front.csv")),
        shown(&out.join("front.svg")),
        shown(&out.join("summary.json")),
        shown(&out.join("particles.pvd"))
    );
    say!(
        "  figure: {}; `harness view {}` writes a viewer",
        shown(&out.join("snapshots").join("front.svg")),
        shown(&out)
    );
    Ok(())
}

/// Instants of the dam break's snapshot panel.
pub(super) const DAM_PANEL: usize = 6;

/// The dam break's panel: the recorded frames, each captioned with the
/// Martin & Moyce point nearest it in nondimensional time `T = t sqrt(2g/a)`
/// (`k = sqrt(2g/a)`; the frame is the first step at or after it).
pub(super) fn dam_break_figure(
    name: &str,
    run: &DamBreakRun,
    k: f64,
    points: &[f64],
) -> Result<String, HarnessError> {
    let fs = &run.frames.frames;
    let shown: Vec<Shown> = fs
        .iter()
        .map(|f| {
            let t = f.time as f64;
            let near = points
                .iter()
                .copied()
                .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                .unwrap_or(t);
            Shown {
                frame: f,
                caption: format!(
                    "Martin & Moyce point at T = {:.3}; this step T = {:.3}",
                    near * k,
                    t * k
                ),
            }
        })
        .collect();
    let top = fs.iter().map(|f| f.p_max()).fold(0.0f32, f32::max);
    Ok(panel_svg(
        &format!("{name}: the collapsing column at the times of the Martin & Moyce data"),
        &shown,
        top,
    ))
}
