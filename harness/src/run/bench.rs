//! `harness bench`: wall time and phase split of the block drop (1000 kg/m^3)
//! and the plate at 2 degrees over fixed simulated intervals that include the
//! impact, on one thread, through the one run pipeline
//! ([`crate::run::pipeline`]) with the core's phase marks.

use crate::error::HarnessError;
use crate::output::progress::Slot;
use crate::run::pipeline::{prepare_on, End, Layout, Probe, Step};
use mps_core::cases::{BlockCase, DamBreakCase, PlateCase};
use mps_core::{LinearSolverKind, Phase};
use std::cell::Cell;
use std::time::Instant;

/// Which case a bench row measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchCase {
    /// Block drop at 1000 kg/m^3, 0 to [`BLOCK_INTERVAL`] s.
    Block,
    /// Plate at 2 degrees, 0 to [`PLATE_INTERVAL`] s.
    Plate,
    /// The peer-comparison dam break ([`dam_break_case`]), 0 to
    /// [`DAM_BREAK_INTERVAL`] s.
    DamBreak,
}

/// Simulated interval of the block bench (s): the block meets the water at
/// about 0.14 s.
pub const BLOCK_INTERVAL: f32 = 0.25;
/// Simulated interval of the plate bench (s): first contact at about
/// 0.038 s, the Cp peaks by 0.052 s.
pub const PLATE_INTERVAL: f32 = 0.06;
/// Simulated interval of the dam-break bench (s).
pub const DAM_BREAK_INTERVAL: f32 = 0.2;

/// The dam break of the comparison with MPS-Basic (C++/Eigen): `l0` = 5 mm,
/// a column 52 particles wide and 104 high in a tank four columns long
/// (6830 particles with 3 wall layers), the radii 2.1 `l0` (number density,
/// gradient) and 3.1 `l0` (Laplacian), and a step of 1 ms (`dt_max`; the
/// Courant limit at 1.0 stays above it while the surge is below 5 m/s).
pub fn dam_break_case() -> DamBreakCase {
    let mut c = DamBreakCase::standard();
    c.width = 52;
    c.config.kernel.l0 = 0.005;
    c.config.kernel.re_small = 2.1;
    c.config.kernel.re_lap = 3.1;
    c.config.time.dt_max = 1.0e-3;
    c.config.time.courant = 1.0;
    c
}

/// Phase names, in the order of [`Phase`].
pub const PHASES: [&str; 6] = [
    "explicit",
    "neighbours",
    "density+surface",
    "PPE assembly",
    "PPE solve",
    "rest",
];

/// One timed run.
#[derive(Clone, Debug)]
pub struct RunStats {
    /// Wall time of the time loop (s).
    pub wall: f64,
    /// Seconds per phase.
    pub phases: [f64; 6],
    /// Steps taken.
    pub steps: u64,
    /// Particles.
    pub particles: usize,
    /// Sum and largest PPE iterations.
    pub iterations: (u64, u32),
    /// Largest final residual and unconverged solves.
    pub worst_residual: f32,
    /// Solves that missed the tolerance.
    pub unconverged: u32,
    /// Largest gauge maximum (Pa), a check that runs agree.
    pub peak: f32,
    /// The PPE tolerance used.
    pub tolerance: f32,
    /// Sum over the steps of the Laplacian's stored entries and of the
    /// PPE's unknowns (the bytes one product streams, see [`report`]).
    pub matrix: (u64, u64),
    /// Sum over the steps of the Laplacian's stored entries times the
    /// step's operator products (what the solve streams).
    pub entry_products: u64,
    /// Sum over the steps of the operator products.
    pub products: u64,
}

/// The bench's probe: PPE iterations and residuals; the phase marks go to
/// the clock shared with the time loop's `mark`.
struct BenchProbe<'a> {
    last: &'a Cell<Instant>,
    it_sum: u64,
    it_max: u32,
    worst: f32,
    entries: u64,
    unknowns: u64,
    entry_products: u64,
    products: u64,
}

impl Probe for BenchProbe<'_> {
    type Output = RunStats;
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        let r = step.report;
        self.it_sum += r.iterations as u64;
        self.it_max = self.it_max.max(r.iterations);
        self.worst = self.worst.max(r.residual);
        self.entries += r.entries as u64;
        self.unknowns += r.unknowns as u64;
        self.entry_products += r.entries as u64 * r.products as u64;
        self.products += r.products as u64;
        // The loop's own bookkeeping between steps is in no phase.
        self.last.set(Instant::now());
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<RunStats, HarnessError> {
        let (s, stats) = (end.solver, end.stats);
        let peak = s.gauges().iter().map(|g| g.max).fold(0.0f32, f32::max);
        Ok(RunStats {
            wall: stats.wall_seconds,
            // Filled in by `time_loop`, whose `mark` times them.
            phases: [0.0; 6],
            steps: stats.steps as u64,
            particles: s.len(),
            iterations: (self.it_sum, self.it_max),
            worst_residual: self.worst,
            unconverged: stats.unconverged,
            peak,
            tolerance: s.config().linear_solver.tolerance,
            matrix: (self.entries, self.unknowns),
            entry_products: self.entry_products,
            products: self.products,
        })
    }
}

fn time_loop<const N: usize, const M: usize>(
    case: &impl Layout,
    t_end: f32,
) -> Result<RunStats, HarnessError> {
    let ready = prepare_on::<BenchProbe, N, M>(case)
        .map_err(|e| HarnessError::runtime(format!("bench: {e}")))?;
    let last = Cell::new(Instant::now());
    let mut phases = [0f64; 6];
    let probe = BenchProbe {
        last: &last,
        it_sum: 0,
        it_max: 0,
        worst: 0.0,
        entries: 0,
        unknowns: 0,
        entry_products: 0,
        products: 0,
    };
    let slot = Slot::new("bench", t_end as f64);
    let mut mark = |ph: Phase| {
        let now = Instant::now();
        phases[ph.index()] += (now - last.get()).as_secs_f64();
        last.set(now);
    };
    let opts = crate::run::pipeline::RunOptions {
        snaps: None,
        allow_unhealthy: false,
        mark: &mut mark,
    };
    let mut stats = ready.run(probe, "bench", t_end as f64, &slot, opts)?;
    stats.phases = phases;
    Ok(stats)
}

/// Runs one case once with the given solver choice.
pub fn run_once<const N: usize, const M: usize>(
    case: BenchCase,
    solver: LinearSolverKind,
) -> Result<RunStats, HarnessError> {
    match case {
        BenchCase::Block => {
            let mut c = BlockCase::paper(1000.0);
            c.config.linear_solver.kind = solver;
            time_loop::<N, M>(&c, BLOCK_INTERVAL)
        }
        BenchCase::Plate => {
            let mut c = PlateCase::paper(2.0);
            c.config.linear_solver.kind = solver;
            time_loop::<N, M>(&c, PLATE_INTERVAL)
        }
        BenchCase::DamBreak => {
            let mut c = dam_break_case();
            c.config.linear_solver.kind = solver;
            time_loop::<N, M>(&c, DAM_BREAK_INTERVAL)
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v[v.len() / 2]
}

/// Formats the bench table of `runs` (at least one) of `case`.
pub fn report(case: BenchCase, label: &str, runs: &[RunStats]) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let walls: Vec<f64> = runs.iter().map(|r| r.wall).collect();
    let (mn, mx) = walls
        .iter()
        .fold((f64::MAX, 0f64), |(a, b), w| (a.min(*w), b.max(*w)));
    let med = median(walls.clone());
    // The run whose wall time is the median gives the split.
    let mi = walls.iter().position(|w| *w == med).unwrap_or(0);
    let r = &runs[mi];
    let (name, interval) = match case {
        BenchCase::Block => ("block 1000 kg/m^3", BLOCK_INTERVAL),
        BenchCase::Plate => ("plate 2 deg", PLATE_INTERVAL),
        BenchCase::DamBreak => ("dam break l0 = 5 mm, 52 x 104, dt 1 ms", DAM_BREAK_INTERVAL),
    };
    let _ = writeln!(
        o,
        "bench {name} [{label}]: 0 to {interval} s simulated, {} particles, {} run(s), {}",
        r.particles,
        runs.len(),
        if mps_core::PARALLEL {
            "products on two threads (feature parallel)"
        } else {
            "one thread"
        }
    );
    let _ = writeln!(
        o,
        "  wall time      median {med:.3} s   (min {mn:.3}, max {mx:.3})"
    );
    let ms = 1e3 * med / r.steps as f64;
    let _ = writeln!(
        o,
        "  steps          {}   {ms:.2} ms/step   {:.3e} particle-steps/s",
        r.steps,
        (r.steps as f64 * r.particles as f64) / med
    );
    let _ = writeln!(
        o,
        "  PPE            {:.1} iterations/step (max {}), worst residual {:.2e} (tolerance {:.0e}), {} unconverged",
        r.iterations.0 as f64 / r.steps as f64,
        r.iterations.1,
        r.worst_residual,
        r.tolerance,
        r.unconverged
    );
    // One Laplacian product streams a u16 column and an f32 weight per
    // entry, and two markers (6 B each) per row, and reads and writes the
    // vectors (8 B per row); the gathers of x are mostly cache hits.
    let (entries, rows) = (r.matrix.0 as f64 / r.steps as f64, r.particles as f64);
    let _ = writeln!(
        o,
        "  matrix         {:.0} Laplacian entries/step ({:.1} per unknown, {:.0} unknowns): {:.2} MB per product",
        entries,
        entries / (r.matrix.1 as f64 / r.steps as f64).max(1.0),
        r.matrix.1 as f64 / r.steps as f64,
        (6.0 * entries + 20.0 * rows) / 1e6
    );
    let total: f64 = r.phases.iter().sum();
    let _ = write!(o, "  split (ms/step)");
    for (n, t) in PHASES.iter().zip(r.phases) {
        let _ = write!(
            o,
            "  {n} {:.2} ({:.0}%)",
            1e3 * t / r.steps as f64,
            100.0 * t / total.max(1e-12)
        );
    }
    let _ = writeln!(o);
    // Rates per unit of work, to read against the machine's own (below).
    let steps = r.steps.max(1) as f64;
    let ns = |phase: usize, per: f64| 1e9 * r.phases[phase] / per.max(1.0);
    let _ = writeln!(
        o,
        "  rates          solve {:.2} ns per Laplacian entry and product ({:.1} products/step, {:.0} us each; the projection's two gathers included)  assembly {:.2} ns per stored entry  density+surface {:.0} ns per particle",
        ns(4, r.entry_products as f64),
        r.products as f64 / steps,
        1e6 * r.phases[4] / (r.products as f64).max(1.0),
        ns(3, r.matrix.0 as f64),
        ns(2, steps * r.particles as f64)
    );
    if case != BenchCase::DamBreak {
        // A check that runs agree (the dam break has no gauge).
        let _ = writeln!(o, "  largest gauge maximum {:.1} Pa", r.peak);
    }
    o
}

/// The machine's streaming rate on the shape of the plate's Laplacian
/// product (11 532 rows x 47 entries, a u16 column and an f32 weight each:
/// a 3.4 MB matrix, in this machine's L3), in ns per entry, best of 20: a
/// plain loop that reads each entry once (four running sums, no indexing,
/// nothing a product could skip). A product cannot stream its matrix
/// faster; its own rate read against this one says how far it is from the
/// machine's limit.
pub fn streaming_rate() -> f64 {
    const ENTRIES: usize = 11_532 * 47;
    let mut seed = 12_345u32;
    let mut next = move || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        seed >> 8
    };
    let col: Vec<u16> = (0..ENTRIES).map(|_| (next() % 11_532) as u16).collect();
    let w: Vec<f32> = (0..ENTRIES)
        .map(|_| (next() % 1000) as f32 * 1e-3)
        .collect();
    let mut best = f64::MAX;
    for _ in 0..20 {
        let t = Instant::now();
        let mut a = [0.0f32; 4];
        for (c, v) in col.chunks_exact(4).zip(w.chunks_exact(4)) {
            for l in 0..4 {
                a[l] += v[l] + c[l] as f32;
            }
        }
        std::hint::black_box((a[0] + a[1]) + (a[2] + a[3]));
        best = best.min(t.elapsed().as_secs_f64());
    }
    1e9 * best / ENTRIES as f64
}
