//! Lab: how still water starts, in the 20 x 20 tank of the physics test
//! (l0 = 1 cm, the default scheme, two-level solver). Prints the fastest
//! fluid particle every 0.02 s and the largest speed over the run, in % of
//! sqrt(g h).
//!
//! `still_start [SHIFT END_S DENSITY_TIME_S DT_MAX_S BLEND SETTLE_S]`;
//! during SETTLE_S before the clock starts, fluid velocities are multiplied
//! by exp(-dt/DAMP) each step (env `DAMP`, s; unset: set to 0). Env `HEX`
//! (an x offset in l0) puts the fluid on a triangular lattice in the square
//! tank, `HEXWALL` water and walls on the physics test's `TriangularPool`; `NOCLAMP` keeps negative pressures. The figures of
//! docs/impact-physics.md ("Ways tried to start ...") come from it.
use mps_core::cases::{add_tank, add_triangular_pool, Tank, TriangularPool};
use mps_core::{Config, Domain, Kind, LinearSolverKind, Solver};
type Small = Solver<1400, { 1400 * mps_core::ENTRIES_PER_PARTICLE }>;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let shift: f32 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let end: f32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(0.6);
    let tdens: f32 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.01);
    let mut s: Box<Small> = Box::new(Solver::new());
    let mut cfg = {
        let mut c = Config::default();
        c.linear_solver.kind = LinearSolverKind::PcgCoarse;
        c.kernel.l0 = 0.01;
        c.time.dt_max = 1.0e-3;
        c.domain = Domain {
            xmin: -0.055,
            ymin: -0.035,
            xmax: 0.245,
            ymax: 0.40,
        };
        c
    };
    cfg.pressure.source.set_density_time(tdens);
    if let Some(d) = args.get(4) {
        cfg.time.dt_max = d.parse().unwrap();
    }
    if let Some(b) = args.get(5) {
        cfg.pressure.operator = mps_core::config::PpeOperator::Projection {
            blend: b.parse().unwrap(),
        };
    }
    if shift > 0.0 {
        cfg.shifting = Some(mps_core::config::Shifting { coefficient: shift });
    }
    if std::env::var("NOCLAMP").is_ok() {
        cfg.pressure.clamp_negative = false;
    }
    s.reset(cfg).unwrap();
    if std::env::var("HEXWALL").is_ok() {
        // Water and walls on one triangular lattice: the physics test's pool.
        let pool = TriangularPool {
            columns: 20,
            rows: 21,
            wall_layers: 3,
            side_rows: 32,
        };
        add_triangular_pool(&mut *s, &pool).unwrap();
    } else {
        if let Ok(off) = std::env::var("HEX") {
            // Triangular fluid (offset `off` l0) in the square tank.
            let (dx, dy) = TriangularPool::spacing(0.01);
            let off: f32 = off.parse().unwrap_or(0.0);
            for j in 0..21 {
                for i in 0..18 {
                    let x = off * 0.01 + (i as f32 + 0.5 * (j % 2) as f32) * dx;
                    s.add_particle(Kind::Fluid, x, j as f32 * dy).unwrap();
                }
            }
        } else {
            for j in 0..20 {
                for i in 0..20 {
                    s.add_particle(Kind::Fluid, i as f32 * 0.01, j as f32 * 0.01)
                        .unwrap();
                }
            }
        }
        add_tank(
            &mut *s,
            &Tank {
                inner_width: 20,
                side_height: 30,
                wall_layers: 3,
                dummy_layers: 0,
            },
        )
        .unwrap();
    }
    let sgh = (9.81f32 * 0.195).sqrt();
    let relax: f32 = args.get(6).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let damp: f32 = std::env::var("DAMP")
        .ok()
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.0);
    // Still water keeps dt = dt_max.
    let k = if damp > 0.0 {
        (-cfg.time.dt_max / damp).exp()
    } else {
        0.0
    };
    while s.time() < relax {
        s.step().unwrap();
        for i in 0..s.len() {
            if s.particles().kind[i] == Kind::Fluid {
                let (u, v) = (s.particles().u[i], s.particles().v[i]);
                s.set_velocity(i, k * u, k * v).unwrap();
            }
        }
    }
    let end = end + s.time();
    let mut next = 0.0;
    let mut vall = 0.0f32;
    while s.time() < end {
        let r = s.step().unwrap();
        let p = s.particles();
        let mut best = (0.0f32, 0usize);
        for i in 0..s.len() {
            if p.kind[i] == Kind::Fluid {
                let v = p.u[i].hypot(p.v[i]);
                if v > best.0 {
                    best = (v, i);
                }
            }
        }
        vall = vall.max(best.0);
        if r.time >= next {
            let k = best.1;
            println!(
                "t={:.3} dt={:.1e} vmax={:.1}% at ({:.3},{:.3}) surf={} u={:.3} v={:.3} p={:.0}",
                r.time,
                r.dt,
                100.0 * best.0 / sgh,
                p.x[k],
                p.y[k],
                s.is_surface(k),
                p.u[k],
                p.v[k],
                p.p[k]
            );
            next += 0.02;
        }
    }
    println!("vmax all {:.2}%", 100.0 * vall / sgh);
}
