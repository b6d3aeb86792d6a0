//! `harness validate`: every check of the solver against a reference, one
//! Markdown report with its figures and a PASS/FAIL per check against a
//! stated tolerance.
//!
//! A check is one file of this folder and its [`Check`]: the runs it reads
//! ([`RunKey`]: still water, the dam break, the plate at an angle, the
//! wedge at a deadrise), its verdicts ([`Verdict`]: what is compared, the
//! measured value, the tolerance, pass or fail) and its section of the
//! report. [`CHECKS`] lists them in the report's order. The runs that the
//! checks name are made once each (two checks of the 0 degree plate read
//! the same run), on the harness's worker pool.
//!
//! Adding a check is its file (its `CHECK`: [`Check::new`] of its runs and
//! its judge) and its line in the `checks!` list of this file (which
//! declares the module and puts it in [`CHECKS`]); a check that reads runs
//! another check names costs no extra run. A check of a case that no
//! [`RunKey`] names also needs the key and the run's construction
//! ([`runs`]).

use crate::cli::Cli;
use crate::error::HarnessError;
use crate::output::progress::{hms, Mode};
use crate::output::{prepare_dir, write_file};
use crate::run::job::shown;
use crate::run::validation;
use std::path::Path;
use std::time::Instant;

pub mod runs;

pub use runs::{Inputs, RunKey, Runs};

/// Plate end time of `converge plate` and `validate` (s): the peaks come at 0.039-0.052 s.
pub const PLATE_SHORT_END: f64 = 0.06;
/// Block end time of `converge block` (s): the impact peak comes at about 0.145 s.
pub const BLOCK_SHORT_END: f64 = 0.3;
/// Angles of the plate's checks besides 0 degrees: the transducer Cp
/// against the like-for-like reference and the impulse at every gauge.
pub const PLATE_ANGLES: [f32; 5] = [2.0, 4.0, 6.0, 8.0, 10.0];

/// Declares each check's module (its file in this folder, whose `CHECK` is
/// the [`Check`]) and lists the checks, in the report's order, in
/// [`CHECKS`]; a new check is its file and one line here.
macro_rules! checks {
    ($($module:ident),* $(,)?) => {
        $(mod $module;)*
        /// The checks, in the report's order.
        pub const CHECKS: &[Check] = &[$($module::CHECK),*];
    };
}

checks! {
    hydrostatic,
    dam_break,
    plate_symmetry,
    plate_impulse,
    plate_reference,
    plate_impulse_angles,
    plate_energy,
    plate_raw_peak,
    wedge,
}

/// One comparison: a row of the report's summary table.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// What is compared with what.
    pub what: String,
    /// The measured value, as printed.
    pub measured: String,
    /// The tolerance, as printed.
    pub tolerance: String,
    /// Whether the measured value is within the tolerance.
    pub pass: bool,
}

impl Verdict {
    /// Its summary row, `| what | measured | tolerance | PASS |`.
    pub fn row(&self) -> String {
        format!(
            "| {} | {} | {} | {} |\n",
            self.what,
            self.measured,
            self.tolerance,
            pass_fail(self.pass)
        )
    }
}

/// What a check gives the report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Section {
    /// Its summary rows.
    pub verdicts: Vec<Verdict>,
    /// Its section of the report (Markdown, ending with a blank line).
    pub body: String,
}

/// Writes one file of the report's folder: its name and its text.
pub type Put<'a> = dyn Fn(&str, String) -> Result<(), HarnessError> + 'a;

/// What a check makes of the runs it reads: its verdicts and its section of
/// the report; its figures and tables are written with `put`.
pub type Judge = fn(&Inputs, &Runs, &Put) -> Result<Section, HarnessError>;

/// A check of `harness validate`: the runs it reads and what it makes of them.
pub struct Check {
    runs: fn() -> Vec<RunKey>,
    judge: Judge,
}

impl Check {
    /// The check that reads the runs `runs` gives and makes its section with `judge`.
    pub const fn new(runs: fn() -> Vec<RunKey>, judge: Judge) -> Check {
        Check { runs, judge }
    }

    /// The runs it reads, in the order they appear in its section.
    pub fn runs(&self) -> Vec<RunKey> {
        (self.runs)()
    }

    /// Its verdicts and its section of the report ([`Judge`]).
    pub fn judge(&self, inputs: &Inputs, runs: &Runs, put: &Put) -> Result<Section, HarnessError> {
        (self.judge)(inputs, runs, put)
    }
}

/// `"PASS"` or `"FAIL"`.
pub fn pass_fail(ok: bool) -> &'static str {
    if ok {
        "PASS"
    } else {
        "FAIL"
    }
}

/// `harness validate`: every check of [`CHECKS`], one report.
pub fn validate_command(cli: &Cli, cases: &Path) -> Result<(), HarnessError> {
    let inputs = Inputs::load(cli, cases)?;
    // The runs of every check, once each, in the checks' order.
    let mut keys: Vec<RunKey> = Vec::new();
    for check in CHECKS {
        for k in check.runs() {
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    // Every case is checked (and the wedges built once) before the output
    // folder is made: bad input leaves no files.
    let tasks = keys
        .iter()
        .map(|k| inputs.task(*k))
        .collect::<Result<Vec<_>, _>>()?;
    let out = cli
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join("validate"));
    prepare_dir(
        &out,
        "output directory",
        crate::output::claim::Purpose::Validate,
    )?;
    say!(
        "harness: validate: {} check(s) of {}; {} case(s) at a time -> {}",
        CHECKS.len(),
        inputs.describe(&keys),
        cli.threads(),
        shown(&out)
    );
    let t0 = Instant::now();
    let results = validation::run_tasks(tasks, cli.threads(), Mode::detect(cli.quiet));
    let total = t0.elapsed().as_secs_f64();
    let runs = Runs::new(
        keys.iter()
            .copied()
            .zip(results)
            .map(|(k, r)| r.map(|p| (k, p))),
    )?;
    let put = |name: &str, text: String| -> Result<(), HarnessError> {
        write_file(&out.join(name), text.as_bytes())
    };
    let mut summary =
        String::from("| check | measured | tolerance | result |\n| --- | --- | --- | --- |\n");
    let mut body = String::new();
    for check in CHECKS {
        let s = check.judge(&inputs, &runs, &put)?;
        for v in &s.verdicts {
            summary.push_str(&v.row());
        }
        body.push_str(&s.body);
    }
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    let head = format!(
        "# Validation report\n\nWritten by `harness validate` ({build} build, {} case(s) at a time): {} runs in {} wall time (the harness's clock).\n\n## Summary\n\n{summary}\n",
        cli.threads(),
        runs.len(),
        hms(total)
    );
    let report = format!("{head}{body}## Runs\n\n{}", runs.table());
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
