//! The subcommands: every input is checked and every case built before any
//! output directory is created, so that bad input leaves no files.

mod bench;
pub mod collect;
pub mod converge;
pub mod dam_break;
mod entry;
pub mod hydrostatic;
mod list;
mod plate;
pub use entry::main_with_args;
use plate::{run_plates, PlateList};
pub mod view;
pub mod wedge;

use crate::analysis::reference::Reference;
use crate::analysis::sweep::{SweepRow, ROW_FILE};
use crate::analysis::wagner_plate::PlateReference;
use crate::casefile::{
    self, block_file, check_block, check_plate_case, plate_file, BlockSpec, CaseSpec, PlateSpec,
};
use crate::cli::{angle_label, density_label, Cli, Command, DensityArg, Shard, SweepCase};
use crate::error::HarnessError;
use crate::output::plot;
use crate::output::progress::Mode;
use crate::output::{prepare_dir, write_file};
use crate::report::{self, pretty};
use crate::run::job::{self, counts_line, shown, Job, Outcome};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Runs one case on a large-stack worker with progress ([`run_single`]).
pub(crate) fn one<T: Send + 'static>(
    cli: &Cli,
    name: &str,
    end: f64,
    run: impl FnOnce(&crate::output::progress::Slot, &str) -> Result<T, HarnessError> + Send + 'static,
) -> Result<T, HarnessError> {
    crate::run::pool::run_single(name, end, Mode::detect(cli.quiet), run)
}

/// Refuses a global option the command does not use (an option that is
/// silently ignored lets a user believe it took effect).
fn check_globals(cli: &Cli) -> Result<(), HarnessError> {
    // Which of --out, --end-time, --output-interval, --cases, --jobs each
    // command reads.
    let (name, uses): (&str, [bool; 5]) = match &cli.command {
        Command::Plate { .. }
        | Command::Block { .. }
        | Command::Run { .. }
        | Command::Sweep { .. }
        | Command::Wedge { .. } => ("", [true; 5]),
        Command::Dambreak => ("dambreak", [true, true, true, true, false]),
        Command::Hydrostatic => ("hydrostatic", [true, true, true, true, false]),
        Command::Validate => ("validate", [true, true, false, true, true]),
        Command::Converge { .. } => ("converge", [true, true, false, true, true]),
        Command::Collect { .. } => ("collect", [true, false, false, false, false]),
        Command::View { .. } => ("view", [false; 5]),
        Command::List => ("list", [false, false, false, true, false]),
        Command::Bench { .. } => ("bench", [false; 5]),
    };
    let given = [
        ("--out", cli.out.is_some()),
        ("--end-time", cli.end_time.is_some()),
        ("--output-interval", cli.output_interval.is_some()),
        ("--cases", cli.cases.is_some()),
        ("--jobs", cli.jobs.is_some()),
    ];
    for (k, (opt, set)) in given.iter().enumerate() {
        if *set && !uses[k] {
            return Err(HarnessError::input(format!(
                "{opt} is not used by `harness {name}`; leave it out (see `harness {name} --help`)"
            )));
        }
    }
    Ok(())
}

/// Runs a parsed command line.
pub fn run(cli: &Cli) -> Result<(), HarnessError> {
    check_globals(cli)?;
    let cases = cases_dir(cli);
    match &cli.command {
        Command::List => list::list(&cases),
        Command::Bench {
            which,
            runs,
            solver,
            matrix_free,
        } => bench::bench(which, *runs, *solver, *matrix_free),
        Command::Plate { angle } => {
            let spec = plate_file(&cases.join("plate.toml"))?;
            run_plates(cli, &cases, &spec, PlateList::one(&[*angle], "plate", true))
        }
        Command::Block { density } => {
            let spec = block_file(&cases.join("block.toml"))?;
            match density {
                DensityArg::One(d) => run_blocks(cli, &spec, &[*d], true, None),
                DensityArg::All => {
                    let ds = spec.file.block.densities_kg_m3.clone();
                    run_blocks(cli, &spec, &ds, false, Some("block_all".into()))
                }
            }
        }
        Command::Run { case } => match casefile::load(case)? {
            CaseSpec::Plate(spec) => {
                let a = spec.case.angle_deg;
                run_plates(cli, &cases, &spec, PlateList::one(&[a], &stem(case), false))
            }
            CaseSpec::Block(spec) => {
                let stem = stem(case);
                let ds = spec.file.block.densities_kg_m3.clone();
                let group = (ds.len() > 1).then(|| format!("{stem}_all"));
                run_blocks_named(cli, &spec, &ds, false, group, &stem)
            }
            CaseSpec::DamBreak(spec) => {
                crate::commands::dam_break::dam_break_command(cli, &cases, &spec, &stem(case))
            }
            CaseSpec::Hydrostatic(spec) => {
                crate::commands::hydrostatic::hydrostatic_command(cli, &spec, &stem(case))
            }
            CaseSpec::Wedge(spec) => {
                let d = spec.case.deadrise_deg;
                crate::commands::wedge::wedge_command(cli, &spec, d, false)
            }
        },
        Command::Wedge { deadrise } => {
            let spec = casefile::wedge_file(&cases.join("wedge.toml"))?;
            crate::commands::wedge::wedge_command(cli, &spec, *deadrise, true)
        }
        Command::Dambreak => {
            let spec = crate::casefile::dam_break_file(&cases.join("dambreak.toml"))?;
            crate::commands::dam_break::dam_break_command(cli, &cases, &spec, "dambreak")
        }
        Command::Hydrostatic => {
            let spec = crate::casefile::hydrostatic_file(&cases.join("hydrostatic.toml"))?;
            crate::commands::hydrostatic::hydrostatic_command(cli, &spec, "hydrostatic")
        }
        Command::Converge {
            case,
            angle,
            density,
        } => crate::commands::converge::converge_command(cli, &cases, *case, *angle, *density),
        Command::Validate => crate::validate::validate_command(cli, &cases),
        Command::Collect { dirs } => crate::commands::collect::collect_command(cli, dirs),
        Command::View { dir, every } => crate::commands::view::view_command(dir, every.get()),
        Command::Sweep {
            case: SweepCase::Plate,
            angles,
            shard,
        } => {
            let spec = plate_file(&cases.join("plate.toml"))?;
            let list = match angles {
                Some(a) => a.0.clone(),
                None => spec.file.sweep.angles_deg.clone(),
            };
            if list.is_empty() {
                return Err(HarnessError::input("--angles: the list is empty"));
            }
            for (k, a) in list.iter().enumerate() {
                if list[..k].iter().any(|b| (a - b).abs() < 1e-6) {
                    return Err(HarnessError::input(format!(
                        "--angles: angle {a} deg is given twice"
                    )));
                }
            }
            run_plates(cli, &cases, &spec, PlateList::sweep(&list, *shard))
        }
    }
}

/// The cases directory: `--cases`, else `./cases` when it holds case files,
/// else the repository's `cases/`.
pub fn cases_dir(cli: &Cli) -> PathBuf {
    if let Some(d) = &cli.cases {
        return d.clone();
    }
    let local = Path::new("cases");
    if local.join("plate.toml").is_file() || local.join("block.toml").is_file() {
        return local.to_path_buf();
    }
    let repo = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../cases"));
    repo.canonicalize().unwrap_or(repo)
}

/// The files a command writes into its (staging) folder, recorded as they
/// are written, so that its `outputs:` line names exactly those.
struct Outputs<'a> {
    dir: &'a Path,
    names: Vec<&'static str>,
}

impl<'a> Outputs<'a> {
    fn new(dir: &'a Path) -> Self {
        Outputs {
            dir,
            names: Vec::new(),
        }
    }
    /// Writes `name` (a path below the folder).
    fn write(&mut self, name: &'static str, bytes: &[u8]) -> Result<(), HarnessError> {
        crate::output::write_file(&self.dir.join(name), bytes)?;
        self.names.push(name);
        Ok(())
    }
    /// Names `name`, written by the run itself (the VTK collection).
    fn by_the_run(&mut self, name: &'static str) {
        self.names.push(name);
    }
}

/// Prints the line that lists the files a command wrote in `out`, in
/// `files`' order (`  outputs: a, b, ...`).
fn say_outputs(out: &Path, files: &[&str]) {
    let shown: Vec<String> = files.iter().map(|f| shown(&out.join(f))).collect();
    say!("  outputs: {}", shown.join(", "));
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into())
}

/// Output folders: a single case in `--out` or `out/<name>`; a group in
/// `--out` or `out/<group>`, one sub-folder per case.
fn out_dirs(
    cli: &Cli,
    names: &[String],
    group: &Option<String>,
) -> (Option<PathBuf>, Vec<PathBuf>) {
    match group {
        None => {
            let d = cli
                .out
                .clone()
                .unwrap_or_else(|| Path::new("out").join(&names[0]));
            (None, vec![d])
        }
        Some(g) => {
            let root = cli.out.clone().unwrap_or_else(|| Path::new("out").join(g));
            let dirs = names.iter().map(|n| root.join(n)).collect();
            (Some(root), dirs)
        }
    }
}

fn create_dirs(root: &Option<PathBuf>, dirs: &[PathBuf]) -> Result<(), HarnessError> {
    if let Some(r) = root {
        prepare_dir(r, "output directory", crate::output::claim::Purpose::Group)?;
    }
    // A case's own folder is made when its run completes (it is written
    // in a staging folder beside it); here its parent is checked.
    for d in dirs {
        crate::output::prepare_parent(d, crate::output::claim::Purpose::Case)?;
    }
    Ok(())
}

fn run_blocks(
    cli: &Cli,
    spec: &BlockSpec,
    densities: &[f32],
    from_cli: bool,
    group: Option<String>,
) -> Result<(), HarnessError> {
    run_blocks_named(cli, spec, densities, from_cli, group, "block")
}

fn run_blocks_named(
    cli: &Cli,
    spec: &BlockSpec,
    densities: &[f32],
    from_cli: bool,
    group: Option<String>,
    prefix: &str,
) -> Result<(), HarnessError> {
    for (k, d) in densities.iter().enumerate() {
        if densities[..k].contains(d) {
            return Err(casefile::key_error(
                &spec.path,
                &spec.text,
                "block",
                "densities_kg_m3",
                &format!("density {d} is listed twice"),
            ));
        }
    }
    let settings = cli.settings(spec.settings);
    let names: Vec<String> = densities
        .iter()
        .map(|d| format!("{prefix}_{}", density_label(*d)))
        .collect();
    let mut cases_v = Vec::new();
    for d in densities {
        let case = spec.file.case_at(*d);
        check_block(spec, &case, from_cli)?;
        cases_v.push(case);
    }
    let (root, dirs) = out_dirs(cli, &names, &group);
    let mut jobs = Vec::new();
    for ((case, name), dir) in cases_v.into_iter().zip(&names).zip(&dirs) {
        jobs.push(job::prepare_block(
            name.clone(),
            &spec.path,
            &spec.text,
            case,
            spec.analysis,
            settings,
            dir.clone(),
        )?);
    }
    create_dirs(&root, &dirs)?;
    say!(
        "harness: {} case(s) from {}: end time {} s, VTK snapshots every {} s",
        jobs.len(),
        shown(&spec.path),
        settings.end_time,
        settings.output_interval
    );
    say!("  {}", counts_line(&jobs[0].built.counts, "rigid"));
    for j in &jobs {
        if let job::JobCase::Block(case, _) = &j.case {
            say!(
                "  {}: density {} kg/m^3 -> {}",
                j.name,
                case.density,
                shown(&j.out_dir)
            );
        }
    }
    let results = job::execute(jobs, cli.threads(), Mode::detect(cli.quiet));
    let total = results.len();
    let (ok, failed) = summarise(results, |o| {
        report::as_block(o).map(|b| {
            let (text, summary) = report::block_report(o, b);
            (text, summary, Vec::new())
        })
    })?;
    if let Some(root) = &root {
        let runs: Vec<(&Outcome, &job::BlockOutcome)> = ok
            .iter()
            .filter_map(|o| report::as_block(o).map(|b| (o, b)))
            .collect();
        if !runs.is_empty() {
            let (text, j) = report::block_all_report(&runs);
            let pts: Vec<(f64, f64)> = runs
                .iter()
                .map(|(_, b)| (b.case.density as f64, b.impact_peak as f64))
                .collect();
            // The report's fit, computed from the same points (not read back
            // from its JSON).
            let (xs, ys): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
            let fit = crate::analysis::trend::linear_fit(&xs, &ys).map(|(a, b, _)| (a, b));
            let svg_path = root.join("peak_vs_density.svg");
            write_file(&svg_path, plot::peak_vs_density(&pts, fit)?.as_bytes())?;
            let summary_path = root.join("summary.json");
            let summary = json!({"group": "block", "case_file": shown(&spec.path), "result": j,
                "outputs": {"peak_vs_density_svg": shown(&svg_path)}});
            write_file(&summary_path, pretty(&summary).as_bytes())?;
            say!("\n{}", text.trim_end());
            say!("  outputs: {}, {}", shown(&svg_path), shown(&summary_path));
        }
    }
    finish(failed, total)
}

/// The run's error: a single case's own (not printed before, see
/// [`summarise`]); of several cases, a count (each was printed).
fn finish(failed: Vec<HarnessError>, total: usize) -> Result<(), HarnessError> {
    match failed.len() {
        0 => Ok(()),
        1 if total == 1 => Err(failed
            .into_iter()
            .next()
            .unwrap_or_else(|| HarnessError::runtime("a case failed"))),
        n => Err(HarnessError::runtime(format!(
            "{n} of {total} cases failed (see above)"
        ))),
    }
}

/// Splits finished runs into outcomes and errors. For each outcome that
/// `report` describes, writes its `summary.json` and the extra files it
/// gives (name, text) into the case folder, and prints its text; of
/// several cases each error is printed as it comes, so one failed case does
/// not hide the others (a single case's error is printed once, by `main`).
fn summarise(
    results: Vec<Result<Outcome, HarnessError>>,
    report: impl Fn(&Outcome) -> Option<(String, serde_json::Value, Vec<(&'static str, String)>)>,
) -> Result<(Vec<Outcome>, Vec<HarnessError>), HarnessError> {
    let mut ok = Vec::new();
    let mut failed = Vec::new();
    let several = results.len() > 1;
    for r in results {
        match r {
            Ok(o) => {
                let shown_text = match report(&o) {
                    Some((text, summary, files)) => {
                        write_file(&o.stage.join("summary.json"), pretty(&summary).as_bytes())?;
                        for (name, body) in files {
                            write_file(&o.stage.join(name), body.as_bytes())?;
                        }
                        Some(text)
                    }
                    None => None,
                };
                // The result is complete: it replaces the previous one.
                crate::output::commit_staging(&o.stage, &o.out_dir)?;
                if let Some(text) = shown_text {
                    say!("\n{}", text.trim_end());
                }
                ok.push(o);
            }
            Err(e) => {
                if several {
                    {
                        use std::io::Write as _;
                        let _ = writeln!(std::io::stderr(), "harness: error: {e}");
                    }
                }
                failed.push(e);
            }
        }
    }
    Ok((ok, failed))
}
