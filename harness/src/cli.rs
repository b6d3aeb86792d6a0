//! The command line (clap derive) and the parsers of its values.

use clap::{Parser, Subcommand, ValueEnum};
use std::num::NonZeroUsize;
use std::path::PathBuf;

pub use crate::analysis::sweep::Shard;
use crate::casefile::RunSettings;

/// Runs the paper's two MPS cases (Lee et al. 2008) and compares them with
/// the reference table in `cases/reference/`.
#[derive(Parser, Debug, Clone)]
#[command(name = "harness", version, about, long_about = None)]
pub struct Cli {
    /// Output directory (default: out/CASE/ under the current directory).
    #[arg(long, global = true, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Simulated end time (s); overrides the case file's output.end_time_s.
    #[arg(long, global = true, value_name = "SECONDS", value_parser = parse_seconds, allow_hyphen_values = true)]
    pub end_time: Option<f64>,
    /// Interval of the VTK snapshots (s); overrides output.output_interval_s.
    #[arg(long, global = true, value_name = "SECONDS", value_parser = parse_seconds, allow_hyphen_values = true)]
    pub output_interval: Option<f64>,
    /// No progress display and no informational lines (results are still printed).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Directory of the case files (default: ./cases if it exists, else the
    /// repository's cases/).
    #[arg(long, global = true, value_name = "DIR")]
    pub cases: Option<PathBuf>,
    /// Cases run at once by `sweep`, `block all`, `converge` and `validate` (default: available cores).
    #[arg(long, global = true, value_name = "N")]
    pub jobs: Option<NonZeroUsize>,
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug, Clone, PartialEq)]
pub enum Command {
    /// Forced entry of the flat plate at an incident angle (paper section 4.2): `2deg`, `2`, `2.5deg`.
    Plate {
        /// Incident angle in degrees, 0 to 45 (`2deg`, `2`, `2.5deg`).
        #[arg(value_parser = parse_angle, allow_hyphen_values = true)]
        angle: f32,
    },
    /// Water entry of a symmetric wedge at constant speed (cases/wedge.toml)
    /// against the exact similarity solution and Wagner: `30deg`, `20`.
    Wedge {
        /// Deadrise angle in degrees, in (0, 90) (`30deg`, `20`).
        #[arg(value_parser = parse_deadrise, allow_hyphen_values = true)]
        deadrise: f32,
    },
    /// Free drop of the rigid block (paper section 4.1): a density in kg/m^3 or `all`.
    Block {
        /// Block density in kg/m^3 (any positive value), or `all` for the
        /// densities of cases/block.toml (500, 1000, 2000).
        #[arg(value_parser = parse_density, allow_hyphen_values = true)]
        density: DensityArg,
    },
    /// Runs a case file as it is.
    Run {
        /// The case file (TOML).
        case: PathBuf,
    },
    /// Runs a case over a range of parameters in parallel.
    ///
    /// Writes one sub-folder per case into `--out` (default out/sweep_plate),
    /// each with its results and `sweep_row.json` (the case's row of the
    /// sweep table), and, for the whole sweep, the table: cp_vs_angle.csv,
    /// cp_vs_angle.svg and summary.json, rows sorted by angle.
    Sweep {
        /// The case to sweep.
        case: SweepCase,
        /// Angles to run (comma-separated, each `2`, `2deg` or a range `0..10`
        /// in 1-degree steps); default: sweep.angles_deg of cases/plate.toml.
        #[arg(long, value_parser = parse_angle_list, allow_hyphen_values = true)]
        angles: Option<AngleList>,
        /// Run only shard K of N (1 <= K <= N): the angles at positions K,
        /// K+N, K+2N, ... of the angle list, in the order given (round robin).
        /// A shard writes its cases' folders but no sweep table (a table
        /// left in --out by an earlier run is removed, it would no longer
        /// describe the folder); `harness collect` makes the table of all
        /// shards. A shard that gets no angle (N larger than the list) runs
        /// nothing, writes nothing and succeeds.
        #[arg(long, value_name = "K/N", value_parser = parse_shard)]
        shard: Option<Shard>,
    },
    /// Makes the sweep table of the case folders of sweeps or sweep shards.
    ///
    /// Reads `sweep_row.json` of every case sub-folder of each DIR (the
    /// `--out` folders of `harness sweep plate [--shard K/N]`), checks that
    /// no angle comes twice, that the rows come from one case file and end
    /// time, and that every angle of their sweeps is there, and writes the
    /// table that one unsharded sweep of those angles writes (cp_vs_angle.csv,
    /// cp_vs_angle.svg, summary.json; rows sorted by angle, wall times as each
    /// case recorded them) into `--out` (default out/collect; it must not be
    /// one of the DIRs, inside one, or hold one). Nothing is written on an error.
    Collect {
        /// Sweep output folders, each holding case sub-folders (e.g. out/shard1 out/shard2).
        #[arg(value_name = "DIR", required = true, num_args = 1..)]
        dirs: Vec<PathBuf>,
    },
    /// Writes DIR/view.html: one self-contained page (no network) that plays
    /// the run's snapshots (colour by pressure, speed or kind), with its
    /// gauge history and key numbers. DIR is a run's output folder (e.g.
    /// out/plate_2deg).
    View {
        /// The run's output folder (holding particles.pvd).
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// Show every K-th snapshot only (the first and the last always):
        /// for runs whose page would exceed the size cap.
        #[arg(long, value_name = "K", default_value_t = NonZeroUsize::MIN)]
        every: NonZeroUsize,
    },
    /// Lists the cases in the cases directory.
    List,
    /// Dam break (cases/dambreak.toml) against Martin & Moyce (1952).
    Dambreak,
    /// Still water (cases/hydrostatic.toml): pressure per row against rho g h.
    Hydrostatic,
    /// Runs a case at l0, l0/sqrt(2), l0/2 and at C, C/2, C/4; prints the
    /// quantity of interest per run and the change between successive runs.
    Converge {
        /// The case: plate (overall Cp), block (impact peak), dambreak (Z at T = 2).
        case: ConvergeCase,
        /// Plate: incident angle (default 2 deg); wedge: deadrise (default the case file's).
        #[arg(long, value_parser = parse_angle, allow_hyphen_values = true)]
        angle: Option<f32>,
        /// Block: density in kg/m^3 (default 2000).
        #[arg(long, value_parser = parse_positive_density, allow_hyphen_values = true)]
        density: Option<f32>,
    },
    /// Runs every validation case and writes out/validate/report.md.
    Validate,
    /// Times the block drop (1000 kg/m^3, 0-0.25 s), the plate at 2 deg
    /// (0-0.06 s) and the peer-comparison dam break (0-0.2 s) on one thread:
    /// median/min/max wall time, steps, PPE iterations and the split of a
    /// step (use a release build).
    Bench {
        /// Cases to time (default: all).
        #[arg(value_enum, value_name = "CASE")]
        which: Vec<BenchArg>,
        /// Timed runs of each case (the median is reported).
        #[arg(long, default_value_t = 3)]
        runs: usize,
        /// PPE solver (the case files' `pcg_coarse`; `--matrix-free` needs
        /// another: the coarse level lives in spare matrix slots).
        #[arg(long, value_enum, default_value_t = SolverArg::PcgCoarse)]
        solver: SolverArg,
        /// Use the matrix-free PPE (the small-RAM mode) instead of the assembled matrix.
        #[arg(long)]
        matrix_free: bool,
    },
}

/// `harness bench` cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BenchArg {
    /// Block drop at 1000 kg/m^3.
    Block,
    /// Plate at 2 degrees.
    Plate,
    /// Dam break at l0 = 5 mm, a 52-particle column (6830 particles), radii 2.1/3.1 l0, dt 1 ms: the peer comparison.
    Dambreak,
}

/// `harness bench --solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Jacobi-preconditioned conjugate gradients.
    Pcg,
    /// Symmetric Gauss-Seidel preconditioned conjugate gradients.
    PcgSgs,
    /// Two-level (coarse-grid) preconditioned conjugate gradients (the default).
    PcgCoarse,
    /// Jacobi iteration.
    Jacobi,
}

/// The cases `converge` knows.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConvergeCase {
    /// The plate entry (overall Cp).
    Plate,
    /// The block drop (impact peak pressure).
    Block,
    /// The dam break (front position Z at T = 2, RMS deviation).
    Dambreak,
    /// The wedge (peak Cp, its position, the force coefficient), at coarser
    /// resolutions than the case file's and at half its step.
    Wedge,
}

/// Parses a positive, finite density (kg/m^3), without `all`.
pub fn parse_positive_density(s: &str) -> Result<f32, String> {
    match parse_density(s)? {
        DensityArg::One(v) => Ok(v),
        DensityArg::All => Err("`all` is not accepted here: give one density in kg/m^3".into()),
    }
}

/// `harness block <density|all>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DensityArg {
    /// One density (kg/m^3).
    One(f32),
    /// The case file's densities.
    All,
}

/// The cases `sweep` knows.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepCase {
    /// The plate over incident angles.
    Plate,
}

/// Parses `K/N` with 1 <= K <= N.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}` is not K/N (e.g. 2/4: the second of 4 shards)"))?;
    let num = |t: &str, what: &str| -> Result<usize, String> {
        t.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}`: {what} `{}` is not a whole number", t.trim()))
    };
    let (index, count) = (num(k, "K")?, num(n, "N")?);
    if count == 0 {
        return Err(format!(
            "`{s}`: N (the number of shards) must be at least 1"
        ));
    }
    if index == 0 || index > count {
        return Err(format!("`{s}`: K must be from 1 to N = {count}"));
    }
    Ok(Shard { index, count })
}

/// A list of angles (degrees), in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleList(pub Vec<f32>);

pub use crate::casefile::MAX_ANGLE_DEG;

/// A finite number of degrees, `2deg`, `2`, `2.5deg`, `2.5°`, `2 deg`
/// (`example` in the message of a word that is not one).
fn parse_degrees(s: &str, example: &str) -> Result<f32, String> {
    let t = s.trim();
    let num = t
        .strip_suffix("degrees")
        .or_else(|| t.strip_suffix("deg"))
        .or_else(|| t.strip_suffix('°'))
        .unwrap_or(t)
        .trim_end();
    let v: f32 = num
        .parse()
        .map_err(|_| format!("`{s}` is not an angle (expected e.g. {example})"))?;
    if !v.is_finite() {
        return Err(format!("`{s}` is not a finite angle"));
    }
    Ok(v)
}

/// Parses an incident angle: `2deg`, `2`, `2.5deg`, `2.5°`, `2 deg`. It must
/// be in [0, 45] degrees.
pub fn parse_angle(s: &str) -> Result<f32, String> {
    let v = parse_degrees(s, "2deg, 2 or 2.5deg")?;
    if !(0.0..=MAX_ANGLE_DEG).contains(&v) {
        return Err(format!(
            "angle {v} deg is outside 0 to {MAX_ANGLE_DEG} degrees"
        ));
    }
    // `-0` is 0 (in the case name and everything written).
    Ok(if v == 0.0 { 0.0 } else { v })
}

/// Parses a wedge's deadrise (`30deg`, `30`, `22.5deg`): a finite number of
/// degrees; its range, (0, 90), is checked with the case
/// ([`crate::casefile::check_wedge_case`]), which says so in one line.
pub fn parse_deadrise(s: &str) -> Result<f32, String> {
    parse_degrees(s, "30deg, 30 or 22.5deg")
}

/// Parses a comma-separated list of angles and ranges `A..B` (inclusive, in
/// 1-degree steps).
pub fn parse_angle_list(s: &str) -> Result<AngleList, String> {
    let mut out = Vec::new();
    for item in s.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!("empty item in the angle list `{s}`"));
        }
        if let Some((a, b)) = item.split_once("..") {
            let a = parse_angle(a)?;
            let b = parse_angle(b)?;
            if b < a {
                return Err(format!("range `{item}` runs backwards"));
            }
            let mut k = 0u32;
            loop {
                let v = a + k as f32;
                if v > b + 1e-4 {
                    break;
                }
                out.push(v);
                k += 1;
            }
        } else {
            out.push(parse_angle(item)?);
        }
    }
    Ok(AngleList(out))
}

/// Parses `all` or a positive, finite density in kg/m^3.
pub fn parse_density(s: &str) -> Result<DensityArg, String> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("all") {
        return Ok(DensityArg::All);
    }
    let v: f32 = t
        .parse()
        .map_err(|_| format!("`{s}` is neither a density in kg/m^3 nor `all`"))?;
    if !v.is_finite() {
        return Err(format!("density `{s}` is not finite"));
    }
    if !(v > 0.0) {
        return Err(format!("density {v} kg/m^3 must be > 0"));
    }
    Ok(DensityArg::One(v))
}

/// Parses a positive, finite time in seconds.
pub fn parse_seconds(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let num = t.strip_suffix('s').unwrap_or(t).trim_end();
    let v: f64 = num
        .parse()
        .map_err(|_| format!("`{s}` is not a time in seconds"))?;
    if !v.is_finite() || !(v > 0.0) {
        return Err(format!("{s} s must be a finite time > 0"));
    }
    Ok(v)
}

/// Formats an angle for case names and tables: `2`, `2.5`.
pub fn angle_label(deg: f32) -> String {
    // `-0` is the angle 0 (`plate -0deg` runs `plate_0deg`).
    let deg = if deg == 0.0 { 0.0 } else { deg };
    short_number(deg)
}

/// Formats a density for case names: `500`, `750.5`, `1e30`.
pub fn density_label(rho: f32) -> String {
    short_number(rho)
}

/// `v` as written for a name: the shortest round-trip form, in exponent
/// notation when it would otherwise take more than a dozen digits (`1e30`,
/// not thirty-one digits).
pub fn short_number(v: f32) -> String {
    let plain = format!("{v}");
    if plain.len() > 12 {
        format!("{v:e}")
    } else {
        plain
    }
}

impl Cli {
    /// The case's run settings with the command line's `--end-time` and
    /// `--output-interval` in force.
    pub fn settings(&self, s: RunSettings) -> RunSettings {
        RunSettings {
            end_time: self.end_time.unwrap_or(s.end_time),
            output_interval: self.output_interval.unwrap_or(s.output_interval),
            allow_unhealthy: s.allow_unhealthy,
        }
    }

    /// Worker threads: `--jobs`, else the available parallelism.
    pub fn threads(&self) -> usize {
        self.jobs.map(|n| n.get()).unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
    }
}
