//! The validation subcommands: `dambreak`, `hydrostatic` (and `run` of their
//! case files), `converge` and `validate` (one Markdown report with its SVG
//! figures and a PASS/FAIL per comparison against a stated tolerance).

use crate::analysis::converge::{self, Study};
use crate::analysis::dam_break::{front_delay, front_deviation, load_martin_moyce, FrontDeviation};
use crate::analysis::reference::wagner_cp;
use crate::analysis::wagner_plate::{self, PlateReference, REFERENCE_NAME};
use crate::casefile::{self, CaseSpec, DamBreakSpec, HydrostaticSpec};
use crate::casefile::{block_file, plate_file};
use crate::cli::{Cli, ConvergeCase};
use crate::error::HarnessError;
use crate::output::plot::{self, Style};
use crate::output::progress::{hms, Mode, Slot};
use crate::output::snapshot::{panel_svg, FrameLog, Shown};
use crate::output::{prepare_dir, prepare_parent, staged, write_file};
use crate::report::pretty;
use crate::run::job::shown;
use crate::run::pool::run_single;
use crate::run::validation::{
    self, dam_break_csv, hydrostatic_csv, run_dam_break, run_hydrostatic, run_plate, symmetry,
    DamBreakRun, FrontRule, HydrostaticRun, PlateRun, Snapshots, Task,
};
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

mod converge_cmd;
mod dam_break;
mod hydrostatic;
mod plate;

pub use converge_cmd::converge_command;
use dam_break::*;
pub use dam_break::{dam_break_command, dam_break_file};
use hydrostatic::*;
pub use hydrostatic::{hydrostatic_command, hydrostatic_file};
use plate::*;

/// Tolerance of the hydrostatic bottom pressure (fraction of `rho g h`, issue 9: 2 %).
pub const HYDROSTATIC_TOLERANCE: f64 = 0.02;
/// Tolerance of the dam-break front: relative RMS deviation (%) for T <= 3.
pub const DAM_BREAK_TOLERANCE_PERCENT: f64 = 10.0;
/// Largest gate delay of the data fitted in the dam-break section (in T):
/// 0.5 is 27 ms for the 2.25 in column, above any hand-lifted gate's
/// opening time that would still let the data be called a dam break.
pub const DAM_BREAK_MAX_DELAY: f64 = 0.5;
/// Tolerance of the plate's transducer Cp against the like-for-like
/// reference ([`crate::analysis::wagner_plate`]), each gauge, 2-10 degrees.
pub const PLATE_TOLERANCE: f64 = 0.15;
/// Symmetry at 0 degrees: `|gauge(-L) - gauge(+L)|` at the peak, fraction of the peak.
pub const SYMMETRY_GAUGE_TOLERANCE: f64 = 0.01;
/// Symmetry at 0 degrees: largest mirror-pair difference, fraction of the peak.
pub const SYMMETRY_PAIR_TOLERANCE: f64 = 0.10;
/// Plate end time of `converge plate` and `validate` (s): the peaks come at 0.039-0.052 s.
pub const PLATE_SHORT_END: f64 = 0.06;
/// Block end time of `converge block` (s): the impact peak comes at about 0.145 s.
pub const BLOCK_SHORT_END: f64 = 0.3;
/// Pressure impulse at 0 degrees: tolerance against potential flow (fraction).
pub const IMPULSE_TOLERANCE: f64 = 0.20;
/// Pressure impulse at 0 degrees: the window of `integral p dt` from the
/// contact (s). 2 ms is 1.6 `l0` of plate travel: the impulsive pulse and
/// not the quasi-steady penetration pressure after it.
pub const IMPULSE_WINDOW: f64 = 0.002;
/// Acoustic limit: Cp below `2 c / U` with `c = 1/sqrt(rho alpha)`.
pub const ACOUSTIC: &str = "Cp < 2c/U, c = 1/sqrt(rho alpha)";
/// Angles of the plate's checks besides 0 degrees: the transducer Cp
/// against the like-for-like reference and the impulse at every gauge.
pub const PLATE_ANGLES: [f32; 5] = [2.0, 4.0, 6.0, 8.0, 10.0];

/// Runs one case on a large-stack worker with progress ([`run_single`]).
pub(crate) fn one<T: Send + 'static>(
    cli: &Cli,
    name: &str,
    end: f64,
    run: impl FnOnce(&Slot, &str) -> Result<T, HarnessError> + Send + 'static,
) -> Result<T, HarnessError> {
    run_single(name, end, Mode::detect(cli.quiet), run)
}

enum Piece {
    Hydro(HydrostaticRun),
    Dam(DamBreakRun),
    Plate(PlateRun),
    Wedge(Box<crate::run::wedge::WedgeRun>),
}

fn pf(ok: bool) -> &'static str {
    if ok {
        "PASS"
    } else {
        "FAIL"
    }
}

/// `harness validate`: every validation case, one report.
pub fn validate_command(cli: &Cli, cases: &Path) -> Result<(), HarnessError> {
    let hspec = hydrostatic_file(&cases.join("hydrostatic.toml"))?;
    let dspec = dam_break_file(&cases.join("dambreak.toml"))?;
    let pspec = plate_file(&cases.join("plate.toml"))?;
    let wspec = crate::casefile::wedge_file(&cases.join("wedge.toml"))?;
    let mut wedges = Vec::new();
    for d in crate::commands::wedge::VALIDATE_DEADRISE {
        let name = format!("wedge_{d}deg");
        wedges.push((
            crate::commands::wedge::checked_case(&wspec, d, false, &name)?,
            name,
        ));
    }
    let data = load_martin_moyce(&cases.join("reference"))?;
    let plate_end = cli.end_time.unwrap_or(PLATE_SHORT_END);
    let mut angles = vec![0.0f32];
    angles.extend_from_slice(&PLATE_ANGLES);
    for a in &angles {
        casefile::check_plate_case(&pspec.path, &pspec.text, &pspec.file.case_at(*a), false)?;
    }
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join("validate"));
    prepare_dir(
        &out,
        "output directory",
        crate::output::claim::Purpose::Validate,
    )?;
    let mut tasks: Vec<Task<Piece>> = Vec::new();
    let (hc, hfrom, hend) = (
        hspec.case,
        hspec.file.analysis.average_from_s,
        hspec.settings.end_time,
    );
    tasks.push(Task {
        name: "hydrostatic".into(),
        end_time: hend,
        cost: 1.0,
        run: Box::new(move |s: &Slot| {
            run_hydrostatic(hc, hfrom, hend, "hydrostatic", s, None).map(Piece::Hydro)
        }),
    });
    let (dc, drule, dend) = (dspec.case, rule_of(&dspec), dspec.settings.end_time);
    tasks.push(Task {
        name: "dambreak".into(),
        end_time: dend,
        cost: 1.0,
        run: Box::new(move |s: &Slot| {
            run_dam_break(dc, drule, dend, "dambreak", s, None, Default::default()).map(Piece::Dam)
        }),
    });
    for a in &angles {
        let case = pspec.file.case_at(*a);
        let name = format!("plate_{a}deg");
        let n2 = name.clone();
        tasks.push(Task {
            name,
            end_time: plate_end,
            cost: 10.0,
            run: Box::new(move |s: &Slot| run_plate(case, plate_end, &n2, s).map(Piece::Plate)),
        });
    }
    for (case, name) in wedges {
        let end = wspec.file.settings(&case).end_time;
        let inst = crate::commands::wedge::instants_of(&wspec.file, &case);
        let a = wspec.file.analysis.average_fraction;
        let contact = crate::casefile::WedgeFile::contact_time(&case);
        let n2 = name.clone();
        tasks.push(Task {
            name,
            end_time: end,
            cost: 30.0,
            run: Box::new(move |s: &Slot| {
                crate::run::wedge::run_wedge(case, contact, &inst, a, end, &n2, s, None)
                    .map(|w| Piece::Wedge(Box::new(w)))
            }),
        });
    }
    say!(
        "harness: validate: hydrostatic ({hend} s), dam break ({dend} s), plate at 0 deg and {}..{} deg ({plate_end} s each), wedge at 30 and 20 deg; {} case(s) at a time -> {}",
        PLATE_ANGLES[0],
        PLATE_ANGLES[PLATE_ANGLES.len() - 1],
        cli.threads(),
        shown(&out)
    );
    let t0 = Instant::now();
    let results = validation::run_tasks(tasks, cli.threads(), Mode::detect(cli.quiet));
    let total = t0.elapsed().as_secs_f64();
    let (mut hydro, mut dam, mut plates) = (None, None, Vec::new());
    let mut wedge_runs = Vec::new();
    for r in results {
        match r? {
            Piece::Hydro(h) => hydro = Some(h),
            Piece::Dam(d) => dam = Some(d),
            Piece::Plate(p) => plates.push(p),
            Piece::Wedge(w) => wedge_runs.push(*w),
        }
    }
    let (Some(hydro), Some(dam)) = (hydro, dam) else {
        return Err(HarnessError::runtime("validate: a case is missing"));
    };
    let mut summary =
        String::from("| check | measured | tolerance | result |\n| --- | --- | --- | --- |\n");
    let mut body = String::new();
    let put = |name: &str, bytes: String| -> Result<(), HarnessError> {
        write_file(&out.join(name), bytes.as_bytes())
    };

    // Hydrostatic.
    put("hydrostatic_profile.csv", hydrostatic_csv(&hydro))?;
    put("hydrostatic_profile.svg", hydrostatic_svg(&hydro)?)?;
    let he = hydro.bottom_error().unwrap_or(f64::NAN);
    let hok = he.abs() <= HYDROSTATIC_TOLERANCE;
    let _ = writeln!(
        summary,
        "| hydrostatic bottom-row pressure vs rho g h | {:+.2} % | within {:.0} % | {} |",
        100.0 * he,
        100.0 * HYDROSTATIC_TOLERANCE,
        pf(hok)
    );
    let _ = writeln!(
        body,
        "## Hydrostatic pressure ({})\n\nStill water ({}), time-averaged over {}-{:.2} s, row by row against `rho g head(j)`, `head(j) = (depth - 1/2 - j) l0` (each particle stands for an `l0` cell, so the surface is half a spacing above the top row).\nBottom row: **{:+.2} %** (tolerance {:.0} %): **{}**.\n\n![hydrostatic profile](hydrostatic_profile.svg)\n\n```text\n{}```\n",
        pf(hok),
        shown(&hspec.path),
        hydro.average_from,
        hydro.stats.time,
        100.0 * he,
        100.0 * HYDROSTATIC_TOLERANCE,
        pf(hok),
        hydrostatic_text(&hydro)
    );

    // Dam break.
    let t_max = dspec.file.analysis.compare_t_max;
    let dev = front_deviation(&dam.nondimensional(), &data, t_max);
    put("dambreak_front.csv", dam_break_csv(&dam))?;
    put("dambreak_front.svg", dam_break_svg(&dam, &data)?)?;
    let rms = dev
        .as_ref()
        .map(|d| d.rms_relative_percent)
        .unwrap_or(f64::NAN);
    let dok = rms <= DAM_BREAK_TOLERANCE_PERCENT;
    let delay_text = delay_phrase(&dam, &data, t_max);
    let _ = writeln!(
        summary,
        "| dam-break front vs Martin & Moyce, T <= {t_max} | RMS {:.1} % ({:.3} in Z, mean {:+.1} %){delay_text} | RMS <= {:.0} % | {} |",
        rms,
        dev.as_ref().map(|d| d.rms_absolute).unwrap_or(f64::NAN),
        dev.as_ref().map(|d| d.mean_relative_percent).unwrap_or(f64::NAN),
        DAM_BREAK_TOLERANCE_PERCENT,
        pf(dok)
    );
    let _ = writeln!(
        body,
        "## Dam break against Martin & Moyce (1952) ({})\n\nSurge front Z = z/a against T = t sqrt(2g/a) ({}); the MPS curve is interpolated linearly at the data's T. RMS deviation over T <= {t_max}: **{:.1} %** (tolerance {:.0} %): **{}**. A positive mean deviation means the simulated front runs ahead of the experiment. The experiment's gate was lifted by hand, so its front starts late by the gate's opening time, which the paper does not give: the delay in [0, {DAM_BREAK_MAX_DELAY}] of T that fits best{delay_text}.\n\n![dam-break front](dambreak_front.svg)\n\n```text\n{}```\n",
        pf(dok),
        shown(&dspec.path),
        rms,
        DAM_BREAK_TOLERANCE_PERCENT,
        pf(dok),
        dam_break_text(&dam, &dev, &delay_text, t_max)
    );

    // Plate at 0 degrees: symmetry.
    let p0 = &plates[0];
    let sym = symmetry(p0);
    if let Some(s) = &sym {
        let mirrored: Vec<(f64, f64)> = s.bottom_row.iter().rev().map(|&(x, p)| (-x, p)).collect();
        put(
            "plate_0deg_symmetry.svg",
            plot::xy_plot(
                &format!("Plate at 0 deg: bottom-row pressure at the peak (t = {:.5} s) and its mirror image", s.time),
                "x along the plate from its centre (m)",
                "pressure (Pa)",
                &[
                    ("P(x)".to_string(), Style::Line, s.bottom_row.clone()),
                    ("P(-x) (mirror image)".to_string(), Style::Dots, mirrored),
                ],
                true,
            )?,
        )?;
    }
    let (sg, sp) = sym
        .as_ref()
        .map(|s| {
            (
                s.gauge_difference.unwrap_or(f64::NAN) / s.peak,
                s.max_pair / s.peak,
            )
        })
        .unwrap_or((f64::NAN, f64::NAN));
    let sok = sg <= SYMMETRY_GAUGE_TOLERANCE && sp <= SYMMETRY_PAIR_TOLERANCE;
    let _ = writeln!(
        summary,
        "| plate 0 deg mirror symmetry at the peak | gauges -L/+L {:.3} %, largest particle pair {:.2} % of the peak | gauges <= {:.0} %, pairs <= {:.0} % | {} |",
        100.0 * sg,
        100.0 * sp,
        100.0 * SYMMETRY_GAUGE_TOLERANCE,
        100.0 * SYMMETRY_PAIR_TOLERANCE,
        pf(sok)
    );
    let mut st = String::new();
    if let Some(s) = &sym {
        let _ = writeln!(
            st,
            "peak {:.1} Pa at t = {:.5} s (Cp {:.1}); |gauge(-L) - gauge(+L)| = {:.2} Pa ({:.3} %); largest |P_k - P_mirror(k)| = {:.1} Pa ({:.2} %) between body particles {} and {}; bottom row only {:.1} Pa ({:.2} %)",
            s.peak,
            s.time,
            p0.cp(),
            s.gauge_difference.unwrap_or(f64::NAN),
            100.0 * sg,
            s.max_pair,
            100.0 * sp,
            s.pair.0,
            s.pair.1,
            s.max_bottom_pair,
            100.0 * s.max_bottom_pair / s.peak
        );
    } else {
        st.push_str("no pressure peak was recorded\n");
    }
    let _ = writeln!(
        body,
        "## Plate at 0 degrees: left-right symmetry ({})\n\nThe flat plate is symmetric about its centre: body particle k = ky nx + kx mirrors ky nx + (nx - 1 - kx). At the step of the overall peak ({plate_end} s run):\n\n```text\n{st}```\n\nTolerances: gauges within {:.0} % and every mirror pair within {:.0} % of the peak: **{}**.\n\n![0-degree symmetry](plate_0deg_symmetry.svg)\n",
        pf(sok),
        100.0 * SYMMETRY_GAUGE_TOLERANCE,
        100.0 * SYMMETRY_PAIR_TOLERANCE,
        pf(sok)
    );

    // Plate at 0 degrees: pressure impulse against potential flow, the
    // acoustic limit and the energy budget.
    let (isum, ibody) = impulse_section(p0, &put)?;
    summary.push_str(&isum);
    body.push_str(&ibody);

    // The plate at every angle: the transducer Cp against the like-for-like
    // reference, and the pressure impulse at every gauge.
    let likes: Vec<Result<PlateReference, String>> = plates
        .iter()
        .map(|p| wagner_plate::for_case(&p.case).map_err(|e| e.to_string()))
        .collect();
    let (psum, pbody) = plate_reference_section(&plates, &likes, &put)?;
    summary.push_str(&psum);
    body.push_str(&pbody);
    let (isum, ibody) = impulse_angles_section(&plates, &likes, &put)?;
    summary.push_str(&isum);
    body.push_str(&ibody);
    // The wedge benchmark.
    wedge_runs.sort_by(|a, b| b.case.deadrise_deg.total_cmp(&a.case.deadrise_deg));
    let (wsum, wbody) =
        crate::commands::wedge::validate_section(&wedge_runs, wspec.file.analysis.bin_l0, &put)?;
    summary.push_str(&wsum);
    body.push_str(&wbody);

    let mut run_lines = String::new();
    let _ = writeln!(
        run_lines,
        "| case | particles | steps | wall (s) |\n| --- | ---: | ---: | ---: |"
    );
    let _ = writeln!(
        run_lines,
        "| hydrostatic | {} | {} | {:.1} |",
        hydro.stats.counts.total(),
        hydro.stats.steps,
        hydro.stats.wall_seconds
    );
    let _ = writeln!(
        run_lines,
        "| dam break | {} | {} | {:.1} |",
        dam.stats.counts.total(),
        dam.stats.steps,
        dam.stats.wall_seconds
    );
    for p in &plates {
        let _ = writeln!(
            run_lines,
            "| plate {} deg | {} | {} | {:.1} |",
            p.case.angle_deg,
            p.stats.counts.total(),
            p.stats.steps,
            p.stats.wall_seconds
        );
    }
    for w in &wedge_runs {
        let _ = writeln!(
            run_lines,
            "| wedge {} deg | {} | {} | {:.1} |",
            w.case.deadrise_deg,
            w.stats.counts.total(),
            w.stats.steps,
            w.stats.wall_seconds
        );
    }
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    let head = format!(
        "# Validation report\n\nWritten by `harness validate` ({build} build, {} case(s) at a time): {} runs in {} wall time (the harness's clock).\n\n## Summary\n\n{summary}\n",
        cli.threads(),
        2 + plates.len() + wedge_runs.len(),
        hms(total)
    );
    let report = format!("{head}{body}## Runs\n\n{run_lines}");
    put("summary.md", head.trim_end().to_string() + "\n")?;
    let report_p = out.join("report.md");
    write_file(&report_p, report.as_bytes())?;
    say!("\n{}", summary.trim_end());
    say!(
        "  total wall time {} ({build} build, --jobs {})",
        hms(total),
        cli.threads()
    );
    say!("  report: {}", shown(&report_p));
    Ok(())
}
