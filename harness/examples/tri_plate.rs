//! Lab: the paper's plate case with the water and the tank on a triangular
//! lattice (`mps_core::cases::TriangularPool`) instead of the square one,
//! to measure whether a stable start arrangement makes the impact loads
//! converge. Not a case-file case yet.
//!
//! `cargo run --release -p harness --example tri_plate -- ANGLE [COURANT_DIVISOR] [END_S] [square]`
//! prints one summary line; the per-step gauges go to /tmp/tri_plate_A_D.csv.
//! Env `NOCLAMP` keeps negative pressures.
use mps_core::cases::{add_tank, add_triangular_pool, PlateCase, TriangularPool};
use mps_core::{BodySpec, Domain, Kind, Motion, PlateSolver, Shape};
use std::fmt::Write as _;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let angle: f32 = a.get(1).map(|v| v.parse().unwrap()).unwrap_or(0.0);
    let div: f32 = a.get(2).map(|v| v.parse().unwrap()).unwrap_or(1.0);
    let end: f32 = a.get(3).map(|v| v.parse().unwrap()).unwrap_or(0.055);
    let square = a.get(4).map(|v| v == "square").unwrap_or(false);
    let c = PlateCase::paper(angle);
    let mut cfg = c.config;
    cfg.time.courant /= div;
    cfg.time.body_courant /= div;
    cfg.time.dt_max /= div;
    // Env `NOCLAMP`: keep negative pressures (the case files clamp them).
    if std::env::var("NOCLAMP").is_ok() {
        cfg.pressure.clamp_negative = false;
    }
    let l0 = cfg.kernel.l0;
    let (dx, dy) = if square {
        (l0, l0)
    } else {
        TriangularPool::spacing(l0)
    };
    // The paper's 10 cm x 10 cm of water in a tank 10 cm wide.
    let pool = TriangularPool {
        columns: (0.1 / dx).round() as u32,
        rows: (0.1 / dy).round() as u32,
        wall_layers: 4,
        side_rows: (0.1 / dy).round() as u32 + 1,
    };
    let cols = if square { 100 } else { pool.columns };
    let rows = if square { 100 } else { pool.rows };
    let ar = angle * (core::f32::consts::PI / 180.0);
    let (sa, ca) = (mps_core::math::sinf(ar), mps_core::math::cosf(ar));
    let hx = (c.plate_nx as f32 - 1.0) * 0.5 * l0;
    let hy = (c.plate_ny as f32 - 1.0) * 0.5 * l0;
    let top_fluid = (rows as f32 - 1.0) * dy;
    let low = top_fluid + l0 + c.gap;
    let cy = low + hx * sa + hy * ca;
    let cx = (cols as f32 - 1.0) * 0.5 * dx;
    let high = cy + hx * sa + hy * ca;
    cfg.domain = Domain {
        xmin: -6.5 * dx,
        ymin: -4.5 * dy,
        xmax: (cols as f32 - 1.0 + 6.5) * dx,
        ymax: (0.1f32).max(high + l0) + c.headroom,
    };
    let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
    s.reset(cfg).unwrap();
    if square {
        s.add_rect(Kind::Fluid, 0.0, 0.0, 100, 100).unwrap();
        add_tank(&mut *s, &c.tank).unwrap();
    } else {
        add_triangular_pool(&mut *s, &pool).unwrap();
    }
    let body = s
        .add_body(BodySpec {
            cx,
            cy,
            nx: c.plate_nx,
            ny: c.plate_ny,
            angle: -ar,
            motion: Motion::Forced {
                vx: 0.0,
                vy: -c.velocity,
            },
            shape: Shape::Rectangle,
        })
        .unwrap();
    for g in c.gauges {
        s.add_transducer(body, g, -hy, c.sensor_face, c.sensor_tau)
            .unwrap();
    }
    let nfluid = s.count(Kind::Fluid);
    let q = 0.5 * 1000.0 * c.velocity as f64 * c.velocity as f64;
    let mut csv = String::from("time_s,dt_s,g0,g1,g2,r0,r1,r2,fluid_ke,fy,excess\n");
    let e0 = s.energy();
    let (mut ke_pre, mut t_contact, mut imp) = (0.0f64, f64::NAN, [0.0f64; 3]);
    let (mut raw_best, mut asym) = (0.0f32, 0.0f32);
    let mut exc = f64::NEG_INFINITY;
    while s.time() < end {
        let r = s.step().unwrap();
        let gs = s.gauges();
        let fy = s.bodies()[body].fy as f64;
        let e = s.energy();
        exc = exc.max(e.excess_over(&e0));
        if t_contact.is_nan() {
            ke_pre = ke_pre.max(e.fluid_kinetic);
            if fy > 200.0 {
                t_contact = (r.time - r.dt) as f64;
            }
        }
        if !t_contact.is_nan() {
            let el = r.time as f64 - t_contact;
            for (k, w) in [0.0005, 0.001, 0.002].iter().enumerate() {
                if el <= *w + 1e-9 {
                    imp[k] += fy * r.dt as f64;
                }
            }
        }
        let m = gs.iter().map(|g| g.value).fold(0.0f32, f32::max);
        if m > raw_best {
            raw_best = m;
            asym = (gs[0].value - gs[2].value).abs() / m;
        }
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.time,
            r.dt,
            gs[0].value,
            gs[1].value,
            gs[2].value,
            gs[0].reading,
            gs[1].reading,
            gs[2].reading,
            e.fluid_kinetic,
            fy,
            e.excess_over(&e0)
        );
    }
    let path = format!(
        "/tmp/tri_plate_{angle}_{div}{}.csv",
        if square { "_sq" } else { "" }
    );
    std::fs::write(&path, csv).unwrap();
    let gs = s.gauges();
    let cp: Vec<String> = gs
        .iter()
        .map(|g| format!("{:.1}", g.reading_max as f64 / q))
        .collect();
    let raw: Vec<String> = gs
        .iter()
        .map(|g| format!("{:.1}", g.max as f64 / q))
        .collect();
    println!(
        "{} angle {angle} C/{div}: {} particles ({nfluid} fluid), {} steps; fluid KE before contact {:.5} J/m; contact {:.5} s; transducer Cp {:?} raw {:?}; -L/+L at the raw peak {:.2} %; plate impulse 0.5/1/2 ms {:.3}/{:.3}/{:.3} N s/m; largest energy excess {:.4} J/m -> {path}",
        if square { "square" } else { "triangular" },
        s.len(), s.steps(), ke_pre, t_contact, cp, raw, 100.0 * asym, imp[0], imp[1], imp[2], exc
    );
}
