//! The wedge body ([`Shape::Wedge`]) and its case ([`WedgeCase`]): the
//! layout's geometry, the typed errors of bad input, and a short entry
//! into water whose pressure is symmetric and pushes the wedge up.
mod common;
use common::{big_stack, body_at_rest, config_in, walled_tank};
use mps_core::cases::{build_wedge, WedgeCase};
use mps_core::rigid::{Body, Kinematics};
use mps_core::{BodySpec, Config, Error, Motion, Param, Shape, Solver};

const L0: f32 = 0.001;

/// A wedge body at `(cx, cy)`, not in a solver.
fn wedge(deadrise_deg: f32, nx: u16, ny: u16, motion: Motion) -> Body {
    let spec = BodySpec {
        cx: 0.3,
        cy: 0.2,
        nx,
        ny,
        angle: 0.0,
        motion,
        shape: Shape::Wedge {
            deadrise: deadrise_deg.to_radians(),
        },
    };
    body_at_rest(spec, spec.particle_count() as usize)
}

fn placed(b: &Body) -> [Vec<f32>; 4] {
    let n = b.count;
    let (mut x, mut y, mut u, mut v) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    b.place(L0, &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v));
    [x, y, u, v]
}

const FORCED: Motion = Motion::Forced { vx: 0.0, vy: -1.0 };

#[test]
fn the_layout_sits_inside_its_faces_mirrored_and_spaced() {
    for deg in [10.0f32, 20.0, 30.0, 45.0] {
        let (nx, ny) = (25u16, 5u16);
        let b = wedge(deg, nx, ny, FORCED);
        let (nx, ny) = (nx as usize, ny as usize);
        assert_eq!(b.count, 2 * nx * ny);
        let (sb, cb) = deg.to_radians().sin_cos();
        let [x, y, _, _] = placed(&b);
        // Depth below each outer face, along its inward normal (right face:
        // (-sin b, cos b) through the keel; left: (sin b, cos b)).
        let depth = |q: (f32, f32)| (-q.0 * sb + q.1 * cb, q.0 * sb + q.1 * cb);
        let mut min_pair = f32::INFINITY;
        for k in 0..b.count {
            let q = b.local(k, L0);
            let (dr, dl) = depth(q);
            assert!(
                dr >= 0.5 * L0 - 1e-6 && dl >= 0.5 * L0 - 1e-6,
                "{deg} deg, particle {k}: depths {dr} {dl}"
            );
            // Placed = reference point + offset (angle 0).
            assert!((x[k] - 0.3 - q.0).abs() < 1e-7 && (y[k] - 0.2 - q.1).abs() < 1e-7);
            for j in 0..k {
                let d = ((x[k] - x[j]).powi(2) + (y[k] - y[j]).powi(2)).sqrt();
                min_pair = min_pair.min(d);
            }
        }
        // The outer rows lie exactly half a spacing inside their face.
        for i in 0..nx {
            let (dr, _) = depth(b.local(i, L0));
            let (_, dl) = depth(b.local(nx * ny + i, L0));
            assert!((dr - 0.5 * L0).abs() < 1e-8, "{deg} deg, right {i}: {dr}");
            assert!((dl - 0.5 * L0).abs() < 1e-8, "{deg} deg, left {i}: {dl}");
        }
        // Deeper layers: layer n at (n + 1/2) l0, every layer's first
        // particle (n, 0) at x = l0/2 cos b from the bisector.
        for n in 0..ny {
            for i in 0..nx {
                let (dr, _) = depth(b.local(n * nx + i, L0));
                assert!(
                    (dr - (n as f32 + 0.5) * L0).abs() < 1e-7,
                    "{deg}: ({n}, {i}) {dr}"
                );
            }
            let (qx, _) = b.local(n * nx, L0);
            assert!(
                (qx - 0.5 * L0 * cb).abs() < 1e-9,
                "{deg}: layer {n} starts at {qx}"
            );
        }
        // Mirror symmetry: particle k of the right face and k of the left.
        for k in 0..nx * ny {
            let (r, l) = (b.local(k, L0), b.local(nx * ny + k, L0));
            assert_eq!(r.0, -l.0, "{deg} deg, {k}");
            assert_eq!(r.1, l.1, "{deg} deg, {k}");
        }
        // The closest pair is across the keel, l0 cos b apart (0.71 l0 at
        // 45 deg, so the 0.8 l0 bound holds up to 36.9 deg).
        assert!(
            (min_pair - L0 * cb).abs() < 1e-6 * L0 + 1e-7,
            "{deg} deg: closest pair {min_pair}, expected {}",
            L0 * cb
        );
        if deg <= 30.0 {
            assert!(min_pair >= 0.8 * L0, "{deg} deg: {min_pair}");
        }
    }
}

#[test]
fn a_forced_wedge_is_rebuilt_identically() {
    let mut b = wedge(30.0, 20, 4, FORCED);
    let [x0, y0, _, _] = placed(&b);
    let n = b.count;
    let (mut x, mut y, mut u, mut v) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for _ in 0..100 {
        b.advance_forced(
            L0,
            1e-4,
            &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v),
        );
    }
    // The same positions as a fresh body placed at the new reference
    // point, bit for bit, and the same shape.
    let mut fresh = wedge(30.0, 20, 4, FORCED);
    fresh.cx = b.cx;
    fresh.cy = b.cy;
    let [fx, fy, _, _] = placed(&fresh);
    assert_eq!((x.clone(), y.clone()), (fx, fy));
    assert!((b.cy - (0.2 - 0.01)).abs() < 1e-6, "{}", b.cy);
    for k in 0..n {
        assert!(((x[k] - b.cx) - (x0[k] - 0.3)).abs() < 1e-7);
        assert!(((y[k] - b.cy) - (y0[k] - 0.2)).abs() < 1e-7);
        assert_eq!((u[k], v[k]), (0.0, -1.0));
    }
}

#[test]
fn a_free_wedge_turns_about_its_centroid() {
    // A rigid motion of the particles (translation T, spin w about the
    // centroid r_g), as a fluid step would give it: (13)-(18) recover T and
    // w, keep r_g where the motion takes it and the shape intact.
    let mut b = wedge(20.0, 15, 3, Motion::Free { density: 500.0 });
    let (qgx, qgy) = b.centroid_local(L0);
    assert!(qgx.abs() < 1e-12 && qgy > 0.0, "{qgx} {qgy}");
    let [mut x, mut y, mut u, mut v] = placed(&b);
    let n = b.count;
    let (gx, gy) = (0.3 + qgx, 0.2 + qgy);
    let (tx, ty, w, dt) = (0.2f64, -0.5f64, 3.0f64, 1e-3f64);
    for k in 0..n {
        let (rx, ry) = (x[k] as f64 - gx, y[k] as f64 - gy);
        u[k] = (tx - w * ry) as f32;
        v[k] = (ty + w * rx) as f32;
        x[k] += (dt * u[k] as f64) as f32;
        y[k] += (dt * v[k] as f64) as f32;
    }
    b.project(
        L0,
        dt as f32,
        &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v),
    );
    assert!((b.omega as f64 - w).abs() < 1e-3 * w, "omega {}", b.omega);
    assert!((b.angle as f64 - w * dt).abs() < 1e-6);
    let mean = |a: &[f32]| a.iter().map(|&t| t as f64).sum::<f64>() / n as f64;
    assert!(
        (mean(&x) - (gx + tx * dt)).abs() < 1e-6,
        "{} {}",
        mean(&x),
        gx + tx * dt
    );
    assert!(
        (mean(&y) - (gy + ty * dt)).abs() < 1e-6,
        "{} {}",
        mean(&y),
        gy + ty * dt
    );
    assert!((mean(&u) - tx).abs() < 1e-4 && (mean(&v) - ty).abs() < 1e-4);
    // The centroid's state is the particles' mean.
    let (px, py, cu, cv) = b.centroid_state(L0);
    assert!((px - mean(&x)).abs() < 1e-6 && (py - mean(&y)).abs() < 1e-6);
    assert!((cu - mean(&u)).abs() < 1e-5 && (cv - mean(&v)).abs() < 1e-5);
    // Pair distances kept (the shape turned, not deformed).
    let [xr, yr, _, _] = placed(&{
        let mut c = b;
        c.angle = 0.0;
        c
    });
    for k in 0..n {
        for j in 0..k {
            let a = ((x[k] - x[j]).powi(2) + (y[k] - y[j]).powi(2)).sqrt();
            let c = ((xr[k] - xr[j]).powi(2) + (yr[k] - yr[j]).powi(2)).sqrt();
            assert!((a - c).abs() < 1e-6, "{k} {j}: {a} {c}");
        }
    }
}

/// A small solver for the error checks.
type Tiny = Solver<2000, 0>;

fn tiny_config() -> Config {
    config_in(L0, (-0.03, -0.03), (0.03, 0.03))
}

fn name(e: Result<impl core::fmt::Debug, Error>) -> Param {
    match e {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an invalid parameter, got {other:?}"),
    }
}

#[test]
fn bad_wedges_give_typed_errors() {
    big_stack(|| {
        let mut s: Box<Tiny> = Box::new(Tiny::new());
        for deg in [0.0f32, 90.0, -5.0, f32::NAN, f32::INFINITY, 120.0] {
            let c = WedgeCase::standard(deg);
            assert_eq!(name(build_wedge(&mut s, &c)), Param::Deadrise, "{deg}");
        }
        let mut c = WedgeCase::standard(30.0);
        c.velocity = 0.0;
        assert_eq!(name(build_wedge(&mut s, &c)), Param::Velocity);
        c.velocity = f32::NAN;
        assert_eq!(name(build_wedge(&mut s, &c)), Param::Velocity);
        let mut c = WedgeCase::standard(30.0);
        // 140 particles a face at 30 deg: a half-width of 121 l0 > 120 l0.
        c.face_particles = 140;
        assert_eq!(name(build_wedge(&mut s, &c)), Param::WedgeWidth);
        let mut c = WedgeCase::standard(30.0);
        c.gap = -1.0;
        assert_eq!(name(build_wedge(&mut s, &c)), Param::Gap);
        c.gap = 0.001;
        c.headroom = f32::NAN;
        assert_eq!(name(build_wedge(&mut s, &c)), Param::Headroom);
        // Too many particles for the capacity: a typed error, no panic.
        let c = WedgeCase::standard(30.0);
        assert!(matches!(
            build_wedge(&mut s, &c),
            Err(Error::CapacityExceeded { .. })
        ));

        // The body itself.
        s.reset(tiny_config()).unwrap();
        let spec = |deadrise: f32, nx: u16, ny: u16| BodySpec {
            cx: 0.0,
            cy: 0.0,
            nx,
            ny,
            angle: 0.0,
            motion: FORCED,
            shape: Shape::Wedge { deadrise },
        };
        let half_pi = core::f32::consts::FRAC_PI_2;
        for d in [0.0, half_pi, -0.1, 2.0, f32::NAN, f32::NEG_INFINITY] {
            assert_eq!(name(s.add_body(spec(d, 5, 2))), Param::Deadrise, "{d}");
        }
        assert_eq!(name(s.add_body(spec(0.5, 0, 2))), Param::BodySize);
        for (nx, ny) in [(250, 5), (u16::MAX, u16::MAX)] {
            assert!(matches!(
                s.add_body(spec(0.5, nx, ny)),
                Err(Error::CapacityExceeded { .. })
            ));
        }
        assert_eq!(s.len(), 0);
        // A wedge that fits (2 x 10 x 2 = 40 particles), and gauges on it.
        let b = s.add_body(spec(0.5, 10, 2)).unwrap();
        assert_eq!(s.len(), 40);
        let (qx, qy) = s.bodies()[b].local(3, L0);
        s.add_gauge(b, qx, qy).unwrap();
        let _ = s.add_transducer(b, qx, qy, 0.005, 1e-4);
        let _ = s.add_transducer(b, 0.0, 0.0, 0.005, 1e-4);
        // Too wide for the domain: out of it, nothing left behind.
        assert!(matches!(
            s.add_body(spec(1.2, 40, 1)),
            Err(Error::OutOfDomain { .. })
        ));
        assert_eq!(s.len(), 40);
    });
}

/// The 30-degree standard case scaled down: 120 x 60 fluid in a tank 120
/// `l0` wide, 25 particles a face (chine 21.9 `l0` from the centre line).
fn small_case() -> WedgeCase {
    let mut c = WedgeCase::standard(30.0);
    c.tank = walled_tank(120, 80, 4);
    c.fluid_nx = 120;
    c.fluid_ny = 60;
    c.face_particles = 25;
    c
}

const SMALL_N: usize = 12_000;
type Small = Solver<SMALL_N, { SMALL_N * mps_core::ENTRIES_PER_PARTICLE }>;

#[test]
fn a_short_entry_pushes_the_wedge_up_symmetrically() {
    big_stack(|| {
        let c = small_case();
        let mut s: Box<Small> = Box::new(Small::new());
        let built = build_wedge(&mut s, &c).unwrap();
        assert_eq!(built.gauges, 0);
        let need = c.need();
        assert_eq!(need.body, 250);
        assert_eq!(need.total(), built.counts.total() as u64);
        let b0 = s.bodies()[built.body];
        let (kx, ky) = c.keel();
        assert_eq!((b0.cx, b0.cy), (kx, ky));
        // Keel on the centre line, gap above the surface (top row + l0/2).
        assert!((kx - 59.5 * L0).abs() < 1e-7);
        assert!((ky - (59.5 * L0 + c.gap)).abs() < 1e-7);
        let (right, left) = c.surface_rows();
        assert_eq!((right.clone(), left.clone()), (0..25, 125..150));
        let start = b0.start;
        // Step until the keel is 2 l0 under the surface, then 10 more.
        let mut wet = Vec::new();
        for _ in 0..400 {
            s.step().unwrap();
            let b = s.bodies()[built.body];
            if ky - b.cy - c.gap > 2.0 * L0 {
                wet.push(b);
                if wet.len() == 10 {
                    break;
                }
            }
        }
        assert_eq!(wet.len(), 10, "the keel reaches 2 l0 under the surface");
        // Up (the pressure is noisy from step to step: each one and the
        // mean), and no net sideways push.
        let mean_fy = wet.iter().map(|b| b.fy).sum::<f32>() / wet.len() as f32;
        println!(
            "fy over the wetted steps {:?}",
            wet.iter().map(|b| b.fy).collect::<Vec<_>>()
        );
        assert!(
            mean_fy > 0.0,
            "the water pushes the wedge up: mean fy = {mean_fy}"
        );
        for b in &wet {
            assert!(b.fy > 0.0, "fy = {}", b.fy);
            assert!(
                b.fx.abs() < 0.05 * b.fy,
                "symmetric: fx = {}, fy = {}",
                b.fx,
                b.fy
            );
        }
        let p = &s.particles().p;
        let pr: Vec<f32> = right.map(|k| p[start + k]).collect();
        let pl: Vec<f32> = left.map(|k| p[start + k]).collect();
        let top = pr.iter().chain(&pl).fold(0.0f32, |a, &b| a.max(b));
        println!("right {pr:?}\nleft {pl:?}");
        assert!(top > 0.0);
        for i in 0..pr.len() {
            assert!(
                (pr[i] - pl[i]).abs() <= 0.02 * top,
                "pair {i}: {} vs {} (largest {top})",
                pr[i],
                pl[i]
            );
        }
    });
}
