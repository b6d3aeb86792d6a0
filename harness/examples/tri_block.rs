//! Lab: the paper's block drop (section 4.1) on the triangular start lattice
//! of `BlockCase::paper` against the square one (`BlockCase::paper_square`)
//! and against a square pool settled before the block is added, to measure
//! the energy each run creates and the neutral block's largest angle
//! (docs/impact-physics.md, issue 26 points 3 and 7). Not a case-file case:
//! the settled start exists only here.
//!
//! `cargo run --release -p harness --example tri_block -- DENSITY [END_S]
//! [triangular|square|settled] [SETTLE_S]` prints one summary line; with
//! `LAB_TRACE=1` a trace of the angle every 100 steps on standard error.
use mps_core::cases::{add_tank, build_block, BlockCase};
use mps_core::{BodySpec, Kind, Motion, Shape, Solver, ENTRIES_PER_PARTICLE};

const N: usize = mps_core::BLOCK_PARTICLES;
type Lab = Solver<N, { N * ENTRIES_PER_PARTICLE }>;

/// The square pool run `settle` s with its velocities zeroed each step, then
/// the paper's block added over it at rest; returns the body.
fn settled(s: &mut Lab, c: &BlockCase, settle: f32) -> usize {
    // The case's own domain, from building it once.
    build_block(s, c).unwrap();
    let cfg = *s.config();
    s.reset(cfg).unwrap();
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.fluid_nx, c.fluid_ny)
        .unwrap();
    add_tank(s, &c.tank).unwrap();
    while s.time() < settle {
        s.step().unwrap();
        for i in 0..s.len() {
            if s.kind(i) == Some(Kind::Fluid) {
                s.set_velocity(i, 0.0, 0.0).unwrap();
            }
        }
    }
    let l0 = c.config.kernel.l0;
    let hb = (c.block_ny as f32 - 1.0) * 0.5 * l0;
    let body = s
        .add_body(BodySpec {
            cx: (c.tank.inner_width as f32 - 1.0) * 0.5 * l0,
            cy: (c.fluid_ny as f32 - 1.0) * l0 + l0 + c.gap + hb,
            nx: c.block_nx,
            ny: c.block_ny,
            angle: 0.0,
            motion: Motion::Free { density: c.density },
            shape: Shape::Rectangle,
        })
        .unwrap();
    s.add_gauge(body, 0.0, -hb).unwrap();
    body
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let density: f32 = a.get(1).map(|v| v.parse().unwrap()).unwrap_or(1000.0);
    let end: f32 = a.get(2).map(|v| v.parse().unwrap()).unwrap_or(3.0);
    let mode = a.get(3).map(String::as_str).unwrap_or("triangular");
    let settle: f32 = a.get(4).map(|v| v.parse().unwrap()).unwrap_or(2.0);
    let mut s: Box<Lab> = Box::new(Solver::new());
    let body = match mode {
        "triangular" => {
            build_block(&mut *s, &BlockCase::paper(density))
                .unwrap()
                .body
        }
        "square" => {
            build_block(&mut *s, &BlockCase::paper_square(density))
                .unwrap()
                .body
        }
        "settled" => settled(&mut s, &BlockCase::paper_square(density), settle),
        other => panic!("unknown mode {other}: triangular, square or settled"),
    };
    let trace = std::env::var("LAB_TRACE").is_ok();
    let e0 = s.energy();
    let (mut exc, mut t_exc, mut angle_max) = (f64::NEG_INFINITY, 0.0f32, 0.0f32);
    let end = end + s.time();
    while s.time() < end {
        s.step().unwrap();
        let x = s.energy().excess_over(&e0);
        if x > exc {
            (exc, t_exc) = (x, s.time());
        }
        let b = &s.bodies()[body];
        angle_max = angle_max.max(b.angle.abs());
        if trace && s.steps() % 100 == 0 {
            eprintln!(
                "t {:.4} angle {:.3e} omega {:.3e}",
                s.time(),
                b.angle,
                b.omega
            );
        }
    }
    let b = &s.bodies()[body];
    println!(
        "{mode} block {density} kg/m^3, {} particles, {} steps to {end} s: largest excess {exc:+.4} J/m at t = {t_exc:.4} s; largest angle {:.2} deg, final {:.2} deg; final centre y {:.4} m",
        s.len(),
        s.steps(),
        angle_max.to_degrees(),
        b.angle.to_degrees(),
        b.cy
    );
}
