//! Prints a line per step of one regression variant (host, release):
//! PPE iterations and matrix entries, the body's height and speed, the gauge
//! readings and the wall time of the step, to see when the impact happens
//! and to pick the step counts of the variants.
//!
//! `cargo run --release -p mps-regression --example inspect -- plate-2deg [steps]`
use mps_core::{BlockSolver, BlockSolverLean, PlateSolver, PlateSolverLean, Solver};
use mps_regression::{build, variant, Variant};
use std::time::Instant;

fn go<const N: usize, const M: usize>(s: &mut Solver<N, M>, v: &Variant, steps: u32) {
    build(s, v).unwrap();
    println!("{}: {} particles, {} steps", v.name, s.len(), steps);
    let t0 = Instant::now();
    for _ in 0..steps {
        let t = Instant::now();
        let r = s.step().unwrap_or_else(|e| panic!("{e}"));
        let b = s.bodies()[0];
        let g: Vec<String> = s
            .gauges()
            .iter()
            .map(|g| format!("{:.0}", g.value))
            .collect();
        println!(
            "step {:4} t={:.6} dt={:.2e} it={:4} conv={} entries={:6} ({:.2}/p) body y={:.5} vy={:+.4} gauges=[{}] {:.1} ms",
            r.step,
            r.time,
            r.dt,
            r.iterations,
            r.converged,
            r.entries,
            r.entries as f64 / s.len() as f64,
            b.cy,
            b.vy,
            g.join(" "),
            t.elapsed().as_secs_f64() * 1e3
        );
    }
    println!("total {:.2} s", t0.elapsed().as_secs_f64());
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let v = args.first().and_then(|n| variant(n)).unwrap_or_else(|| {
        eprintln!("usage: inspect VARIANT [steps]");
        std::process::exit(2)
    });
    let steps = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(v.steps);
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || match (v.is_block(), v.matrix_free) {
            (true, true) => go(&mut Box::new(BlockSolverLean::new()), v, steps),
            (false, true) => go(&mut Box::new(PlateSolverLean::new()), v, steps),
            (true, false) => go(&mut Box::new(BlockSolver::new()), v, steps),
            (false, false) => go(&mut Box::new(PlateSolver::new()), v, steps),
        })
        .unwrap()
        .join()
        .unwrap();
}
