//! Development probe: runs a case and prints a line per N steps.
use mps_core::cases::{build_block, build_plate, BlockCase, PlateCase};
use mps_core::{BlockSolver, PlateSolver};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).cloned().unwrap_or("block".into());
    let val: f32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(500.0);
    let tend: f32 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    std::thread::Builder::new().stack_size(256 << 20).spawn(move || {
        let t0 = Instant::now();
        if which == "block" {
            let mut s: Box<BlockSolver> = Box::new(BlockSolver::new());
            let b = build_block(&mut s, &BlockCase::paper(val)).unwrap();
            println!("{:?}", b);
            let mut k = 0;
            while s.time() < tend {
                let r = s.step().unwrap();
                k += 1;
                if k % 50 == 0 {
                    let body = s.bodies()[0];
                    println!("t={:.4} dt={:.2e} it={} res={:.1e} conv={} surf={} out={} umax={:.3} body=({:.4},{:.4}) v={:.3} g={:.0} gmax={:.0}",
                        r.time, r.dt, r.iterations, r.residual, r.converged, r.surface, r.out_of_domain, r.u_max, body.cx, body.cy, body.vy, s.gauges()[0].value, s.gauges()[0].max);
                }
            }
        } else {
            let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
            let b = build_plate(&mut s, &PlateCase::paper(val)).unwrap();
            println!("{:?}", b);
            let mut k = 0;
            while s.time() < tend {
                let r = s.step().unwrap();
                k += 1;
                if k % 50 == 0 {
                    let body = s.bodies()[0];
                    let g = s.gauges();
                    println!("t={:.4} dt={:.2e} it={} res={:.1e} conv={} surf={} out={} umax={:.3} body=({:.4},{:.4}) g=[{:.0} {:.0} {:.0}] max=[{:.0} {:.0} {:.0}]",
                        r.time, r.dt, r.iterations, r.residual, r.converged, r.surface, r.out_of_domain, r.u_max, body.cx, body.cy, g[0].value, g[1].value, g[2].value, g[0].max, g[1].max, g[2].max);
                }
            }
            let g = s.gauges();
            let q = 0.5 * 1000.0 * 0.786f32 * 0.786;
            println!("Cp = {:.2} {:.2} {:.2}", g[0].max / q, g[1].max / q, g[2].max / q);
        }
        println!("wall {:.2}s", t0.elapsed().as_secs_f64());
    }).unwrap().join().unwrap();
}
