//! What the particle under the plate's centre does through the contact:
//! per step after the first load on the centre gauge, the centre gauge's
//! point and transducer readings and the velocity of the fluid particle
//! nearest the plate's bottom centre (the particle of the paper's Table 2),
//! to 0.06 s.
//!
//! `cargo run --release -p mps-core --example contact_probe -- ANGLE_DEG [BLEND]`
//! runs `PlateCase::paper(ANGLE_DEG)`, with the projection operator's blend
//! set to `BLEND` if given (`PpeOperator::Projection`; the default is 0.5).
//! Columns: time (ms), step, centre gauge point Cp, centre transducer Cp,
//! the largest point Cp of any gauge so far, and the particle's u, v (m/s)
//! and distance from the bottom centre (in `l0`).
use mps_core::cases::{build_plate, PlateCase};
use mps_core::config::PpeOperator;
use mps_core::PlateSolver;
use std::io::Write;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = || -> ! {
        eprintln!("usage: contact_probe ANGLE_DEG [BLEND]");
        std::process::exit(2)
    };
    let angle: f32 = a
        .get(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| usage());
    let blend: Option<f32> = a.get(2).map(|v| v.parse().unwrap_or_else(|_| usage()));
    // The plate's solver is too large for the main thread's stack.
    std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(move || run(angle, blend))
        .unwrap()
        .join()
        .unwrap();
}

fn run(angle: f32, blend: Option<f32>) {
    let mut c = PlateCase::paper(angle);
    if let Some(b) = blend {
        c.config.pressure.operator = PpeOperator::Projection { blend: b };
    }
    let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
    let built = match build_plate(&mut *s, &c) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("contact_probe: {e}");
            std::process::exit(1)
        }
    };
    let q = 0.5 * c.config.physics.rho * c.velocity * c.velocity;
    let l0 = c.config.kernel.l0;
    let hy = (c.plate_ny as f32 - 1.0) * 0.5 * l0;
    // A closed pipe (`| head`) ends the run quietly.
    let mut out = std::io::stdout().lock();
    if writeln!(
        out,
        "t_ms step centre_cp centre_transducer_cp largest_cp u_m_s v_m_s distance_l0"
    )
    .is_err()
    {
        return;
    }
    while s.time() < 0.06 {
        if let Err(e) = s.step() {
            eprintln!("contact_probe: {e}");
            std::process::exit(1)
        }
        let g = s.gauges();
        if g[1].value <= 0.0 && g[1].reading <= q {
            continue;
        }
        let largest = g.iter().map(|g| g.max).fold(0.0f32, f32::max);
        let b = s.bodies()[built.body];
        // The bottom centre: body-frame (0, -hy) in the global frame.
        let (sa, ca) = (b.angle.sin(), b.angle.cos());
        let centre = (b.cx + sa * hy, b.cy - ca * hy);
        let p = s.particles();
        if let Some((i, d)) = s.nearest_fluid(centre.0, centre.1) {
            let line = writeln!(
                out,
                "{:.4} {} {:.1} {:.1} {:.1} {:.3} {:.3} {:.2}",
                s.time() * 1e3,
                s.steps(),
                g[1].value / q,
                g[1].reading / q,
                largest / q,
                p.u[i],
                p.v[i],
                d / l0
            );
            if line.is_err() {
                return;
            }
        }
    }
}
