//! The gauges' readings against what they measure: a body held still in
//! still water, whose faces carry the hydrostatic pressure.
mod common;
use common::{big_stack, rectangle, still_config, walled_tank};
use mps_core::gauge::Sensor;
use mps_core::{Kind, LinearSolverKind, Motion, Solver};

type Small = Solver<1400, { 1400 * mps_core::ENTRIES_PER_PARTICLE }>;

/// Still water 20 `l0` deep (l0 = 1 cm) with a 4 x 4 body held at rest in
/// place of fluid at mid-depth; transducers with a face of the body's width
/// on its bottom and its top, one of each sensor. Returns the readings
/// (bottom traction, top traction, bottom pressure, top pressure), each
/// averaged over 1.5-2 s, and the hydrostatic pressures at the two faces
/// (the faces half a spacing outside the outer rows; the surface half a
/// spacing above the top row).
fn held_block() -> ([f64; 4], [f64; 2]) {
    big_stack(|| {
        let mut s: Box<Small> = Box::new(Small::new());
        let cfg = still_config(LinearSolverKind::PcgCoarse, 0.245);
        let (l0, g) = (cfg.kernel.l0, -cfg.physics.gy);
        s.reset(cfg).unwrap();
        fill_without_body_region(&mut s);
        let spec = rectangle(0.095, 0.095, 4, 4, Motion::Forced { vx: 0.0, vy: 0.0 });
        let b = s.add_body(spec).unwrap();
        let half = 2.0 * l0;
        let face = 4.0 * l0;
        let tau = 0.0;
        let mut ids = [0usize; 4];
        for (k, (y, sensor)) in [
            (-half + 0.5 * l0, Sensor::Traction),
            (half - 0.5 * l0, Sensor::Traction),
            (-half + 0.5 * l0, Sensor::Pressure),
            (half - 0.5 * l0, Sensor::Pressure),
        ]
        .into_iter()
        .enumerate()
        {
            ids[k] = s.add_transducer(b, 0.0, y, face, tau).unwrap();
            s.set_sensor(ids[k], sensor).unwrap();
        }
        let mut sum = [0.0f64; 4];
        let mut n = 0u32;
        while s.time() < 2.0 {
            s.step().unwrap();
            if s.time() > 1.5 {
                for k in 0..4 {
                    sum[k] += s.gauges()[ids[k]].reading as f64;
                }
                n += 1;
            }
        }
        let surface = 19.5 * l0;
        let (bottom, top) = (spec.cy - half, spec.cy + half);
        let rho_g = (cfg.physics.rho * g) as f64;
        let hydro = [
            rho_g * (surface - bottom) as f64,
            rho_g * (surface - top) as f64,
        ];
        (sum.map(|v| v / n as f64), hydro)
    })
}

/// The still tank's water without the particles where the body goes.
fn fill_without_body_region<const N: usize, const M: usize>(s: &mut Solver<N, M>) {
    for j in 0..20 {
        for i in 0..20 {
            if !((8..12).contains(&i) && (8..12).contains(&j)) {
                s.add_particle(Kind::Fluid, i as f32 * 0.01, j as f32 * 0.01)
                    .unwrap();
            }
        }
    }
    mps_core::cases::add_tank(s, &walled_tank(20, 30, 3)).unwrap();
}

#[test]
fn traction_reads_the_hydrostatic_pressure_on_a_held_body() {
    let (r, hydro) = held_block();
    let names = ["bottom", "top"];
    for f in 0..2 {
        println!(
            "held body, {} face: traction {:.1} Pa, particle pressure {:.1} Pa, hydrostatic {:.1} Pa",
            names[f], r[f], r[2 + f], hydro[f]
        );
    }
    for f in 0..2 {
        let err = (r[f] - hydro[f]) / hydro[f];
        assert!(
            err.abs() < 0.08,
            "{} face: traction {:.1} Pa against rho g h {:.1} Pa ({:+.1} %)",
            names[f],
            r[f],
            hydro[f],
            100.0 * err
        );
    }
}
