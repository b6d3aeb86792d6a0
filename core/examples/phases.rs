//! Development probe: phase split of the plate case over an interval.
use mps_core::cases::{build_plate, PlateCase};
use mps_core::{Phase, PlateSolver};
use std::time::Instant;
fn main() {
    let t_end: f32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.05);
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
            let mut case = PlateCase::paper(2.0);
            if std::env::var("SGS").is_ok() {
                case.config.solver = mps_core::LinearSolverKind::PcgSgs;
            }
            build_plate(&mut s, &case).unwrap();
            let mut acc = [0f64; 6];
            let t0 = Instant::now();
            let (mut it, mut steps) = (0u64, 0u64);
            while s.time() < t_end {
                let mut last = Instant::now();
                let r = s
                    .step_observed(|ph| {
                        let now = Instant::now();
                        let k = match ph {
                            Phase::Explicit => 0,
                            Phase::Neighbours => 1,
                            Phase::Density => 2,
                            Phase::Assembly => 3,
                            Phase::Solve => 4,
                            Phase::Rest => 5,
                        };
                        acc[k] += (now - last).as_secs_f64();
                        last = now;
                    })
                    .unwrap();
                it += r.iterations as u64;
                steps += 1;
            }
            let tot = t0.elapsed().as_secs_f64();
            println!(
                "steps {steps} wall {tot:.2}s {:.2} ms/step, it/step {:.1}",
                1e3 * tot / steps as f64,
                it as f64 / steps as f64
            );
            for (n, a) in [
                "explicit",
                "neighbours",
                "density",
                "assembly",
                "solve",
                "rest",
            ]
            .iter()
            .zip(acc)
            {
                println!(
                    "{n:>10}: {:.2} ms/step ({:.0} %)",
                    1e3 * a / steps as f64,
                    100.0 * a / tot
                );
            }
            let g = s.gauges();
            println!("gauge max {} {} {}", g[0].max, g[1].max, g[2].max);
        })
        .unwrap()
        .join()
        .unwrap();
}
