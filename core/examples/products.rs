//! Times the PPE products of the plate case (2 deg, after a few steps):
//! the Laplacian's (ns per stored entry) and the projection operator's K
//! part (ns per cached pair), best of many repeats.
//! `cargo run --release -p mps-core --features internals --example products`
use mps_core::cases::{build_plate, PlateCase};
use mps_core::ppe::{Densities, Operator, ParticleView, Projection, ProjectionParts};
use mps_core::PlateSolver;
use std::time::Instant;

fn best(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::MAX;
    for _ in 0..40 {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / reps as f64);
    }
    best
}

fn main() {
    std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(|| {
            let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
            build_plate(&mut *s, &PlateCase::paper(2.0)).unwrap();
            for _ in 0..3 {
                s.step().unwrap();
            }
            let a = s.matrix();
            let n = s.len();
            let x: Vec<f32> = (0..n).map(|i| (i % 17) as f32 * 0.1).collect();
            let mut y = vec![0.0f32; n];
            let t = best(100, || a.mul(&x, &mut y));
            let e = a.entries();
            let sum: f64 = y.iter().map(|v| *v as f64).sum();
            println!(
                "Laplacian product: {n} rows, {e} entries: {:.3} ms, {:.3} ns/entry (check {sum:e})",
                t * 1e3,
                t / e as f64 * 1e9
            );
            let p = s.particles();
            let cfg = *s.config();
            let parts = || ProjectionParts {
                particles: ParticleView {
                    grid: s.grid(),
                    x: &p.x,
                    y: &p.y,
                    flags: &p.flags,
                    kind: &p.kind,
                    body: &p.body,
                    densities: Densities {
                        rho: cfg.physics.rho,
                        body: [cfg.physics.rho; mps_core::MAX_BODIES],
                    },
                },
                free: [false; mps_core::MAX_BODIES],
                re: cfg.kernel.re_small * cfg.kernel.l0,
                c0: 2.0 / s.lattice_small().n0,
                rows: n,
                cache: None,
            };
            let mut col = vec![0u16; 80 * n];
            let mut val = vec![0.0f32; 80 * n];
            let fill = parts().fill_cache(&mut col, &mut val).expect("cache fits");
            let lap = a.view();
            let t2 = {
                let (cval, scratch) = val.split_at_mut(fill.row_slots);
                let op =
                    Projection::new(parts().with_cache(&col, cval, fill), &lap, 0.5, 1.0, scratch);
                best(100, || op.apply(&x, &mut y))
            };
            let sum: f64 = y.iter().map(|v| *v as f64).sum();
            println!(
                "projection product (with the Laplacian's): {:.3} ms, K part {:.3} ms (check {sum:e})",
                t2 * 1e3,
                (t2 - t) * 1e3
            );
            let t3 = best(20, || {
                let _ = parts().fill_cache(&mut col, &mut val);
            });
            println!("projection cache fill: {:.3} ms", t3 * 1e3);
        })
        .unwrap()
        .join()
        .unwrap();
}
