//! # harness
//!
//! The desktop harness of `mps-core`: it reads the paper's cases from TOML
//! files in `cases/`, builds them with the core's builders, runs them (in
//! parallel across cases, each single-threaded and deterministic) and
//! compares the results with the reference table in `cases/reference/`.
//! See `harness --help` and the README's "The harness" section.
//!
//! **What a printed load is compared with.** A plate's Cp is the peak
//! reading of a 5 mm, 0.1 ms pressure transducer on its bottom over
//! `0.5 rho U^2`, and its reference is the linear theory of the same plate
//! entering the same tank lower edge first, read by the same transducer
//! ([`analysis::wagner_plate`]); Wagner's `1 + pi^2/(4 tan^2 alpha)`, the
//! point peak of a symmetric wedge, is printed for scale only. The wedge
//! benchmark's Cp is the peak of the pressure along its face (averaged over
//! 2 `l0` and, in the similarity variable, over 20 % of the time) against
//! the exact similarity solution's, and its force against the modified
//! Logvinovich model and Wagner ([`analysis::wedge`]).
//!
//! The layers, each folder using only those below it:
//!
//! | layer | what it holds |
//! |---|---|
//! | [`commands`] | one function per subcommand, thin: check every input, build every case, then create outputs |
//! | [`validate`] | `harness validate`: one file per check behind one interface (its runs, its verdicts, its section of the report) |
//! | [`report`] | end-of-run tables and JSON summaries, the sweep table |
//! | [`analysis`] | Cp and what else is read of a plate run (its impulses, the energy created: [`analysis::plate_run`]), the plate's mirror symmetry, references (the one-sided Wagner plate, the wedge's), the dam-break front, impulse, convergence studies, the sweep rows, the sweep's trend and the block's density fit |
//! | [`run`] | the one time loop with its health verdict (a blow-up stops the run), trackers, the plate's record ([`run::plate`]: one [`run::plate::PlateRun`] for `plate`, `sweep`, `validate` and `converge` alike), runs with and without outputs, the worker pool, bench runs |
//! | [`cli`] | the command line (clap) |
//! | [`casefile`] | case files: schema, checks, messages with lines from spans |
//! | [`output`], [`sizes`], [`error`] | which folders the harness may write (marker, lock), files written atomically, regular files read with a size limit, VTK, SVG plots, snapshot figures (SVG, PNG), progress; compiled capacities; the error type |
//!
//! **Where things are.** A new check of `harness validate`: a file in
//! [`validate`] and its line in the `checks!` list there. A new solver
//! parameter: its group in the core's `config/mod.rs` (field, default, zero
//! placeholder and check side by side; the case files read it with no
//! change here). A new kind of
//! case: its builder in `mps_core::cases`, its tables in `casefile/schema/`,
//! a [`casefile::CaseSpec`] variant with its loader, and a command.

// `!(x > 0.0)` is meant: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![allow(clippy::too_many_arguments, clippy::type_complexity)]

/// `println!` that ignores a closed standard output (e.g. `| head`) instead
/// of panicking. Defined before the modules, which use it.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($t)*) {
            $crate::stdout_failed(e);
        }
    }};
}

/// The first error writing standard output, if any: the process then ends
/// with exit 2 and says so on standard error (a closed or full standard
/// output loses the results; that is not a success).
static STDOUT_ERROR: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Records a failed write to standard output (the `say!` macro calls it).
pub fn stdout_failed(e: std::io::Error) {
    let mut g = STDOUT_ERROR.lock().unwrap_or_else(|p| p.into_inner());
    if g.is_none() {
        *g = Some(e.to_string());
    }
}

/// This process's run id, `PID-NANOS` (its process id and its start in
/// nanoseconds since 1970), written into each summary it makes: files of
/// one result folder come from one run.
pub fn run_id() -> &'static str {
    static ID: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    ID.get_or_init(|| {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        format!("{}-{nanos}", std::process::id())
    })
}

/// Flushes standard output and returns the first error writing it.
pub fn stdout_error() -> Option<String> {
    use std::io::Write as _;
    if let Err(e) = std::io::stdout().flush() {
        stdout_failed(e);
    }
    STDOUT_ERROR
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .clone()
}

pub mod analysis;
pub mod casefile;
pub mod cli;
pub mod commands;
pub mod error;
pub mod output;
pub mod report;
pub mod run;
pub mod sizes;
pub mod validate;

pub use error::HarnessError;
