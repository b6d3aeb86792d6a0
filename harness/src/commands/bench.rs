//! `harness bench`: times the bench cases (`run::bench`) and prints their
//! tables and the machine's streaming rate.

use crate::error::HarnessError;
use crate::run::job;

/// `harness bench`.
pub(super) fn bench(
    which: &[crate::cli::BenchArg],
    runs: usize,
    solver: crate::cli::SolverArg,
    matrix_free: bool,
) -> Result<(), HarnessError> {
    use crate::cli::{BenchArg, SolverArg};
    use crate::run::bench::{report, run_once, BenchCase};
    use mps_core::{LinearSolverKind, BLOCK_PARTICLES, ENTRIES_PER_PARTICLE, PLATE_PARTICLES};
    if runs == 0 {
        return Err(HarnessError::input("bench: --runs must be >= 1"));
    }
    let kind = match solver {
        SolverArg::Pcg => LinearSolverKind::Pcg,
        SolverArg::PcgSgs => LinearSolverKind::PcgSgs,
        SolverArg::PcgCoarse => LinearSolverKind::PcgCoarse,
        SolverArg::Jacobi => LinearSolverKind::Jacobi,
    };
    if matrix_free && kind == LinearSolverKind::PcgCoarse {
        return Err(HarnessError::input(
            "bench: --matrix-free has no spare matrix slots for the coarse level of pcg-coarse: add --solver pcg",
        ));
    }
    let cases: Vec<BenchCase> = if which.is_empty() {
        vec![BenchCase::Block, BenchCase::Plate, BenchCase::DamBreak]
    } else {
        which
            .iter()
            .map(|w| match w {
                BenchArg::Block => BenchCase::Block,
                BenchArg::Plate => BenchCase::Plate,
                BenchArg::Dambreak => BenchCase::DamBreak,
            })
            .collect()
    };
    if cfg!(debug_assertions) {
        println!("note: this is a debug build; benchmark figures are meant for `cargo run --release -p harness -- bench`");
    }
    let label = format!(
        "{:?}{}",
        kind,
        if matrix_free {
            ", matrix-free"
        } else {
            ", assembled matrix"
        }
    );
    for case in cases {
        let mut stats = Vec::new();
        for _ in 0..runs {
            let r = job::on_big_stack("bench", move || {
                const BM: usize = BLOCK_PARTICLES * ENTRIES_PER_PARTICLE;
                const PM: usize = PLATE_PARTICLES * ENTRIES_PER_PARTICLE;
                match (case, matrix_free) {
                    (BenchCase::Block, false) => run_once::<BLOCK_PARTICLES, BM>(case, kind),
                    (BenchCase::Block, true) => run_once::<BLOCK_PARTICLES, 0>(case, kind),
                    (BenchCase::Plate, false) => run_once::<PLATE_PARTICLES, PM>(case, kind),
                    (BenchCase::Plate, true) => run_once::<PLATE_PARTICLES, 0>(case, kind),
                    // 6830 particles: the plate's capacity.
                    (BenchCase::DamBreak, false) => run_once::<PLATE_PARTICLES, PM>(case, kind),
                    (BenchCase::DamBreak, true) => run_once::<PLATE_PARTICLES, 0>(case, kind),
                }
            })?;
            stats.push(r?);
        }
        print!("{}", report(case, &label, &stats));
    }
    println!(
        "machine (this run, one thread): streaming a 3.4 MB matrix (u16 column + f32 weight) {:.2} ns per entry",
        crate::run::bench::streaming_rate()
    );
    Ok(())
}
