//! Times the phases of the plate case's first steps (2 deg), best of
//! several repeats: `cargo run --release -p mps-core --example steps`.
use mps_core::cases::{build_plate, PlateCase};
use mps_core::PlateSolver;
use std::time::Instant;

fn main() {
    std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(|| {
            let steps = 40;
            let mut best = [f64::MAX; 7];
            let mut digest = 0;
            for _ in 0..5 {
                let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
                build_plate(&mut *s, &PlateCase::paper(2.0)).unwrap();
                let mut t = [0.0f64; 7];
                for _ in 0..steps {
                    let mut last = Instant::now();
                    let t0 = last;
                    s.step_observed(|p| {
                        let now = Instant::now();
                        let k = p.index();
                        t[k] += (now - last).as_secs_f64();
                        last = now;
                    })
                    .unwrap();
                    t[6] += t0.elapsed().as_secs_f64();
                }
                for k in 0..7 {
                    best[k] = best[k].min(t[k] / steps as f64 * 1e3);
                }
                digest = s.digest();
            }
            println!(
                "ms/step (best of 5 x {steps} steps): explicit {:.2} neighbours {:.2} density {:.2} assembly {:.2} solve {:.2} rest {:.2} | step {:.2}  digest {digest:016x}",
                best[0], best[1], best[2], best[3], best[4], best[5], best[6]
            );
        })
        .unwrap()
        .join()
        .unwrap();
}
