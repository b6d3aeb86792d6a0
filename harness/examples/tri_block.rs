//! Lab: the paper's block drop (section 4.1) with the water and the tank on
//! a triangular lattice (`mps_core::cases::TriangularPool`) instead of the
//! square one, to measure whether the energy the run creates (1.97 J/m at
//! 1000 kg/m^3) is the square lattice's settling before the contact, and
//! what a still start does to the neutral block's angle. Not a case-file
//! case yet.
//!
//! `cargo run --release -p harness --example tri_block -- DENSITY [END_S] [square]`
//! prints one summary line.
use mps_core::cases::{add_triangular_pool, build_block, BlockCase, TriangularPool};
use mps_core::{BodySpec, Domain, Motion, Shape, Solver, ENTRIES_PER_PARTICLE};

/// Room for the triangular pool, which holds a few more wall particles than
/// the square tank's 3308 in all.
const N: usize = 3600;
type Lab = Solver<N, { N * ENTRIES_PER_PARTICLE }>;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let density: f32 = a.get(1).map(|v| v.parse().unwrap()).unwrap_or(1000.0);
    let end: f32 = a.get(2).map(|v| v.parse().unwrap()).unwrap_or(3.0);
    let square = a
        .get(3)
        .map(|v| v == "square" || v == "settled")
        .unwrap_or(false);
    let settle: f32 = a.get(4).map(|v| v.parse().unwrap()).unwrap_or(0.0);
    let mut c = BlockCase::paper(density);
    if let Ok(v) = std::env::var("LAB_SIDE") {
        c.tank.side_height = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("LAB_PCG") {
        c.config.solver = mps_core::LinearSolverKind::Pcg;
        c.config.tolerance = v.parse().unwrap();
    }
    let l0 = c.config.l0;
    let mut s: Box<Lab> = Box::new(Solver::new());
    let body = if square {
        if settle > 0.0 {
            let mut probe: Box<Lab> = Box::new(Solver::new());
            build_block(&mut *probe, &c).unwrap();
            let cfg = *probe.config();
            s.reset(cfg).unwrap();
            s.add_rect(mps_core::Kind::Fluid, 0.0, 0.0, c.fluid_nx, c.fluid_ny)
                .unwrap();
            mps_core::cases::add_tank(&mut *s, &c.tank).unwrap();
            while s.time() < settle {
                s.step().unwrap();
                for i in 0..s.len() {
                    if s.kind(i) == Some(mps_core::Kind::Fluid) {
                        s.set_velocity(i, 0.0, 0.0).unwrap();
                    }
                }
            }
            let top_fluid = (c.fluid_ny as f32 - 1.0) * l0;
            let hb = (c.block_ny as f32 - 1.0) * 0.5 * l0;
            let body = s
                .add_body(BodySpec {
                    cx: (c.tank.inner_width as f32 - 1.0) * 0.5 * l0,
                    cy: top_fluid + l0 + c.gap + hb,
                    nx: c.block_nx,
                    ny: c.block_ny,
                    angle: 0.0,
                    motion: Motion::Free { density },
                    shape: Shape::Rectangle,
                })
                .unwrap();
            s.add_gauge(body, 0.0, -hb).unwrap();
            body
        } else {
            build_block(&mut *s, &c).unwrap().body
        }
    } else {
        // The paper's 50 x 50 l0 of water in a tank 50 l0 wide, 90 high.
        let (dx, dy) = TriangularPool::spacing(l0);
        let width = c.fluid_nx as f32 * l0;
        let pool = TriangularPool {
            columns: (width / dx).round() as u32,
            rows: (c.fluid_ny as f32 * l0 / dy).round() as u32,
            wall_layers: c.tank.wall_layers,
            side_rows: (c.tank.side_height as f32 * l0 / dy).round() as u32,
        };
        let top_fluid = (pool.rows as f32 - 1.0) * dy;
        let hb = (c.block_ny as f32 - 1.0) * 0.5 * l0;
        let cy = top_fluid + l0 + c.gap + hb;
        let cx = (pool.columns as f32 - 1.0) * 0.5 * dx;
        let l = c.tank.wall_layers as f32;
        let mut cfg = c.config;
        cfg.domain = Domain {
            xmin: -(l + 2.5) * dx,
            ymin: -(l + 0.5) * dy,
            xmax: (pool.columns as f32 - 1.0 + l + 2.5) * dx,
            ymax: (pool.side_rows as f32 * dy).max(cy + hb + l0) + c.headroom,
        };
        s.reset(cfg).unwrap();
        add_triangular_pool(&mut *s, &pool).unwrap();
        let body = s
            .add_body(BodySpec {
                cx,
                cy,
                nx: c.block_nx,
                ny: c.block_ny,
                angle: 0.0,
                motion: Motion::Free { density },
                shape: Shape::Rectangle,
            })
            .unwrap();
        s.add_gauge(body, 0.0, -hb).unwrap();
        body
    };
    let e0 = s.energy();
    let (mut exc, mut t_exc, mut ke_pre, mut angle_max) =
        (f64::NEG_INFINITY, 0.0f32, 0.0f64, 0.0f32);
    let mut contact = f32::NAN;
    let end = end + s.time();
    while s.time() < end {
        s.step().unwrap();
        let e = s.energy();
        let x = e.excess_over(&e0);
        if x > exc {
            (exc, t_exc) = (x, s.time());
        }
        let b = &s.bodies()[body];
        if contact.is_nan() {
            ke_pre = ke_pre.max(e.fluid_kinetic);
            if b.fy.abs() > 1.0 {
                contact = s.time();
            }
        }
        angle_max = angle_max.max(b.angle.abs());
        if std::env::var("LAB_TRACE").is_ok() && s.steps() % 100 == 0 {
            eprintln!(
                "t {:.4} angle {:.3e} cx-c {:.3e} omega {:.3e}",
                s.time(),
                b.angle,
                b.cx - 0.245,
                b.omega
            );
        }
    }
    let b = &s.bodies()[body];
    println!(
        "{} block {density} kg/m^3, {} particles, {} steps to {end} s: fluid KE before the contact (t = {contact:.4} s) at most {ke_pre:.4} J/m; largest excess {exc:+.4} J/m at t = {t_exc:.4} s; largest angle {:.2} deg, final {:.2} deg; final centre y {:.4} m",
        if square { "square" } else { "triangular" },
        s.len(),
        s.steps(),
        angle_max.to_degrees(),
        b.angle.to_degrees(),
        b.cy
    );
}
