//! Seeded random inputs to the public API: every call returns (a value or
//! a typed error) and none panics, in debug and release builds (issue 10).
//! The building blocks behind the `internals` feature are outside this
//! promise and are not called here.
mod common;
use common::{big_stack, config_in, Rng};
use mps_core::cases::{
    add_tank, add_triangular_pool, build_block, build_dam_break, build_hydrostatic, build_plate,
    build_wedge, BlockCase, Counts, DamBreakCase, HydrostaticCase, PlateCase, Tank, TriangularPool,
    WedgeCase,
};
use mps_core::config::{Collision, PpeOperator, Shifting};
use mps_core::kernel::{number_density, weight, Lattice};
use mps_core::rigid::Kinematics;
use mps_core::scalar::{Fix, Scalar};
use mps_core::{BodySpec, Config, Kind, LinearSolverKind, Motion, Shape, Solver, SurfaceTest};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// Steps that ran (to check that the inputs reach the time loop).
static STEPS: AtomicU32 = AtomicU32::new(0);

fn count<T, E>(r: Result<T, E>) {
    if r.is_ok() {
        STEPS.fetch_add(1, Relaxed);
    }
}

type S = Solver<512, 8192>;

/// Random sessions per run (each a few steps of a small case).
const SESSIONS: u64 = 1500;

/// A value that is usually ordinary, sometimes extreme.
fn wild(r: &mut Rng, typical: f32) -> f32 {
    match r.next_u64() % 16 {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => f32::NEG_INFINITY,
        3 => 0.0,
        4 => -typical,
        5 => typical * 1e12,
        6 => f32::MIN_POSITIVE,
        7 => f32::MAX,
        _ => typical * (0.25 + 2.0 * r.unit()),
    }
}

fn wild_u32(r: &mut Rng, typical: u32) -> u32 {
    match r.next_u64() % 10 {
        0 => 0,
        1 => u32::MAX,
        2 => u32::MAX / 2 + 1,
        3 => 1,
        _ => 1 + (r.next_u64() % (2 * typical as u64 + 1)) as u32,
    }
}

fn wild_u16(r: &mut Rng, typical: u16) -> u16 {
    wild_u32(r, typical as u32).min(u16::MAX as u32) as u16
}

fn wild_index(r: &mut Rng, len: usize) -> usize {
    match r.next_u64() % 6 {
        0 => usize::MAX,
        1 => len,
        2 => len + 1 + (r.next_u64() % 1000) as usize,
        _ => (r.next_u64() % (len as u64 + 1)) as usize,
    }
}

fn config(r: &mut Rng) -> Config {
    let base = {
        let mut c = config_in(0.01, (-0.1, -0.1), (0.3, 0.3));
        c.linear_solver.max_iterations = 50;
        c
    };
    let mut c = base;
    // Each field is left alone, or made wild, with a fixed chance.
    // About one field in twelve: most configurations stay valid and run.
    let pick = |r: &mut Rng| r.next_u64() % 12 == 0;
    if pick(r) {
        c.kernel.l0 = wild(r, 0.01);
    }
    if pick(r) {
        c.kernel.re_small = wild(r, 2.1);
    }
    if pick(r) {
        c.kernel.re_lap = wild(r, 4.0);
    }
    if pick(r) {
        c.surface.beta = wild(r, 0.97);
    }
    if pick(r) {
        c.time.courant = wild(r, 0.2);
    }
    if pick(r) {
        c.time.dt_max = wild(r, 1e-3);
    }
    if pick(r) {
        c.physics.rho = wild(r, 1000.0);
    }
    if pick(r) {
        c.physics.gx = wild(r, 1.0);
    }
    if pick(r) {
        c.physics.gy = wild(r, -9.81);
    }
    if pick(r) {
        c.physics.nu = wild(r, 1e-6);
    }
    if pick(r) {
        c.linear_solver.tolerance = wild(r, 1e-6);
    }
    if pick(r) {
        c.linear_solver.max_iterations = wild_u32(r, 50);
        c.linear_solver.max_iterations = c.linear_solver.max_iterations.min(200);
    }
    if pick(r) {
        c.pressure.source.set_relaxation(wild(r, 0.2));
    }
    if pick(r) {
        c.pressure.compressibility = wild(r, 4.5e-10);
    }
    if pick(r) {
        c.collision = Some(Collision {
            distance: wild(r, 0.5),
            restitution: wild(r, 0.2),
        });
    }
    if pick(r) {
        c.shifting = Some(Shifting {
            coefficient: wild(r, 0.02),
        });
    }
    if pick(r) {
        c.pressure.operator = PpeOperator::Projection {
            blend: wild(r, 0.5),
        };
    }
    if pick(r) {
        c.pressure.operator = PpeOperator::Laplacian;
    }
    if pick(r) {
        c.surface.test =
            [SurfaceTest::NumberDensity, SurfaceTest::Enclosure][(r.next_u64() % 2) as usize];
    }
    if pick(r) {
        c.linear_solver.kind = [
            LinearSolverKind::Jacobi,
            LinearSolverKind::Pcg,
            LinearSolverKind::PcgSgs,
            LinearSolverKind::PcgCoarse,
        ][(r.next_u64() % 4) as usize];
    }
    if pick(r) {
        c.time.body_courant = wild(r, 0.05);
    }
    if pick(r) {
        c.pressure.source.set_density_time(wild(r, 0.01));
    }
    if pick(r) {
        c.linear_solver.require_convergence = true;
    }
    if pick(r) {
        c.domain.xmin = wild(r, -0.1);
    }
    if pick(r) {
        c.domain.ymax = wild(r, 0.3);
    }
    c
}

fn tank(r: &mut Rng) -> Tank {
    Tank {
        inner_width: wild_u32(r, 10),
        side_height: wild_u32(r, 10),
        wall_layers: wild_u32(r, 3),
        dummy_layers: wild_u32(r, 1) % 3,
    }
}

/// What every tank case's builder takes, made wild in this order: the
/// configuration, the tank and the fluid block's columns and rows.
fn layout(r: &mut Rng) -> (Config, Tank, u32, u32) {
    (config(r), tank(r), wild_u32(r, 8), wild_u32(r, 8))
}

/// Runs `f` and fails the test, naming the seed and the call, if it panics.
fn no_panic(seed: u64, what: &str, f: impl FnOnce()) {
    if std::env::var("FUZZ_TRACE").is_ok() {
        eprintln!("seed {seed}: {what}");
    }
    if catch_unwind(AssertUnwindSafe(f)).is_err() {
        panic!("seed {seed}: `{what}` panicked");
    }
}

/// Under [`no_panic`]: `build(s)` and, if it succeeds, one step.
fn build_then_step<R, E>(
    seed: u64,
    what: &str,
    s: &mut S,
    build: impl FnOnce(&mut S) -> Result<R, E>,
) {
    no_panic(seed, what, || {
        if build(s).is_ok() {
            count(s.step());
        }
    });
}

/// One random session with a solver: configure, add, step, read.
fn session(seed: u64, s: &mut S) {
    let mut r = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let r = &mut r;
    no_panic(seed, "step before reset", || {
        let _ = s.step();
    });
    let cfg = config(r);
    no_panic(seed, "reset", || {
        let _ = s.reset(cfg);
    });
    let l0 = s.config().kernel.l0;
    for _ in 0..(r.next_u64() % 40) {
        let kind = [Kind::Fluid, Kind::Wall, Kind::Dummy, Kind::Rigid][(r.next_u64() % 4) as usize];
        let (x, y) = (wild(r, 0.05), wild(r, 0.05));
        no_panic(seed, "add_particle", || {
            let _ = s.add_particle(kind, x, y);
        });
    }
    let (nx, ny) = (wild_u32(r, 6), wild_u32(r, 6));
    let (x0, y0) = (wild(r, 0.02), wild(r, 0.02));
    no_panic(seed, "add_rect", || {
        let _ = s.add_rect(Kind::Fluid, x0, y0, nx, ny);
    });
    for _ in 0..(r.next_u64() % 3) {
        let motion = if r.next_u64() % 2 == 0 {
            Motion::Free {
                density: wild(r, 1000.0),
            }
        } else {
            Motion::Forced {
                vx: wild(r, 0.1),
                vy: wild(r, -0.5),
            }
        };
        let spec = BodySpec {
            cx: wild(r, 0.1),
            cy: wild(r, 0.15),
            nx: wild_u16(r, 4),
            ny: wild_u16(r, 3),
            angle: wild(r, 0.1),
            motion,
            shape: if r.next_u64() % 3 == 0 {
                Shape::Wedge {
                    deadrise: wild(r, 0.5),
                }
            } else {
                Shape::Rectangle
            },
        };
        no_panic(seed, "add_body", || {
            let _ = s.add_body(spec);
        });
    }
    for _ in 0..(r.next_u64() % 4) {
        let b = wild_index(r, s.bodies().len());
        let (x, y, face, tau) = (wild(r, 0.01), wild(r, -0.01), wild(r, 0.005), wild(r, 1e-4));
        no_panic(seed, "add_gauge / add_transducer", || {
            let _ = s.add_gauge(b, x, y);
            let _ = s.add_transducer(b, x, y, face, tau);
        });
    }
    for _ in 0..(r.next_u64() % 6) {
        let i = wild_index(r, s.len());
        let (a, b) = (wild(r, 0.1), wild(r, 0.1));
        no_panic(seed, "set_velocity / set_position", || {
            let _ = s.set_velocity(i, a, b);
            let _ = s.set_position(i, a, b);
        });
    }
    for _ in 0..(1 + r.next_u64() % 4) {
        let cap = wild(r, 1e-4);
        no_panic(seed, "step / step_within / rebin", || {
            count(s.step());
            count(s.step_within(cap));
            let _ = s.rebin();
        });
    }
    let i = wild_index(r, s.len());
    let re = wild(r, 2.1);
    no_panic(seed, "read-outs", || {
        let _ = s.number_density_in::<f32>(i, re);
        let _ = s.number_density_in::<Fix>(i, re);
        let _ = (
            s.kind(i),
            s.is_surface(i),
            s.is_active(i),
            s.particles().active(i),
        );
        let _ = (s.count(Kind::Fluid), s.time(), s.steps(), s.last_report());
        let _ = (
            s.energy(),
            s.digest(),
            s.field_digests().combined(),
            Counts::of(s),
        );
        let _ = (s.lattice_small(), s.lattice_lap(), s.gauges().len());
        for b in s.bodies() {
            let _ = (b.local(i, l0), b.is_free(), b.density(1000.0));
            let (mut x, mut y, mut u, mut v) =
                (vec![0.0f32; 3], vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]);
            let mut b = *b;
            b.place(l0, &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v));
            b.project(
                l0,
                1e-4,
                &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v),
            );
            b.advance_forced(
                l0,
                1e-4,
                &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v),
            );
        }
    });
    // The builders, on the same solver, with wild layouts.
    let t = tank(r);
    no_panic(seed, "add_tank / Tank::particle_count", || {
        let _ = t.particle_count();
        let _ = add_tank(s, &t);
    });
    let pool = TriangularPool {
        columns: wild_u32(r, 8),
        rows: wild_u32(r, 6),
        wall_layers: wild_u32(r, 2),
        side_rows: wild_u32(r, 8),
    };
    no_panic(seed, "add_triangular_pool", || {
        let _ = pool.particle_count();
        let _ = TriangularPool::spacing(l0);
        let _ = pool.head(l0);
        let _ = add_triangular_pool(s, &pool);
    });
    let mut plate = PlateCase::paper(wild(r, 4.0));
    (plate.config, plate.tank, plate.fluid_nx, plate.fluid_ny) = layout(r);
    plate.plate_nx = wild_u16(r, 6);
    plate.plate_ny = wild_u16(r, 2);
    plate.velocity = wild(r, 0.786);
    plate.gap = wild(r, 0.01);
    plate.gauges = [wild(r, -0.01), wild(r, 0.0), wild(r, 0.01)];
    plate.sensor_face = wild(r, 0.005);
    plate.sensor_tau = wild(r, 1e-4);
    plate.headroom = wild(r, 0.01);
    build_then_step(seed, "build_plate + step", s, |s| build_plate(s, &plate));
    let mut block = BlockCase::paper(wild(r, 1000.0));
    (block.config, block.tank, block.fluid_nx, block.fluid_ny) = layout(r);
    block.block_nx = wild_u16(r, 4);
    block.block_ny = wild_u16(r, 4);
    block.gap = wild(r, 0.02);
    block.headroom = wild(r, 0.01);
    build_then_step(seed, "build_block + step", s, |s| build_block(s, &block));
    let mut wedge = WedgeCase::standard(wild(r, 30.0));
    (wedge.config, wedge.tank, wedge.fluid_nx, wedge.fluid_ny) = layout(r);
    wedge.face_particles = wild_u16(r, 4);
    wedge.layers = wild_u16(r, 2);
    wedge.velocity = wild(r, 1.0);
    wedge.gap = wild(r, 0.01);
    wedge.headroom = wild(r, 0.01);
    build_then_step(seed, "build_wedge + step", s, |s| {
        let _ = (
            wedge.keel(),
            wedge.half_width(),
            wedge.surface_rows(),
            wedge.need(),
        );
        build_wedge(s, &wedge)
    });
    let mut dam = DamBreakCase::standard();
    dam.config = config(r);
    dam.width = wild_u32(r, 8);
    build_then_step(seed, "build_dam_break", s, |s| {
        let _ = (dam.a(), dam.tank());
        build_dam_break(s, &dam)
    });
    let mut still = HydrostaticCase::standard();
    still.config = config(r);
    still.width = wild_u32(r, 6);
    still.depth = wild_u32(r, 6);
    let j = wild_u32(r, 4);
    build_then_step(seed, "build_hydrostatic", s, |s| {
        let _ = (still.head(j), still.tank());
        build_hydrostatic(s, &still)
    });
    // The kernel, the lattice constants and the scalars.
    let (a, b) = (wild(r, 1.0), wild(r, 2.1));
    no_panic(seed, "kernel / scalar", || {
        let _ = weight(a, b);
        let _ = weight(Fix::from_f32(a), Fix::from_f32(b));
        let _ = number_density([a, b, a * b], b);
        let _ = number_density([Fix::from_f32(a), Fix::from_f32(b)], Fix::from_f32(b));
        let _ = Lattice::new(b);
        let (x, y) = (Fix::from_f32(a), Fix::from_f32(b));
        // Through the trait: `fixed`'s own inherent `sqrt` panics on
        // negative values, `Scalar::sqrt` gives 0.
        let _ = (
            Scalar::add(x, y),
            Scalar::sub(x, y),
            Scalar::mul(x, y),
            Scalar::div(x, y),
        );
        let _ = (Scalar::sqrt(x), Scalar::to_f32(x));
        let _ = (Scalar::div(a, b), Scalar::sqrt(a), Scalar::mul(a, b));
    });
}

#[test]
fn the_public_api_does_not_panic_on_random_input() {
    big_stack(|| {
        let mut s: Box<S> = Box::new(S::new());
        for seed in 0..SESSIONS {
            session(seed, &mut s);
        }
        let n = STEPS.load(Relaxed);
        println!("{n} steps ran in {SESSIONS} sessions");
        assert!(
            n as u64 > SESSIONS,
            "only {n} steps ran: the inputs do not reach the time loop"
        );
    });
}

/// The triangular pool's closed-form count is the count of its particles.
#[test]
fn triangular_pool_count_matches_its_particles() {
    big_stack(|| {
        let mut s: Box<S> = Box::new(S::new());
        for (columns, rows, wall_layers, side_rows) in
            [(2, 1, 1, 1), (5, 4, 2, 6), (6, 3, 3, 3), (7, 5, 1, 9)]
        {
            let p = TriangularPool {
                columns,
                rows,
                wall_layers,
                side_rows,
            };
            s.reset(config_in(0.01, (-0.05, -0.05), (0.15, 0.15)))
                .unwrap();
            add_triangular_pool(&mut *s, &p).unwrap();
            assert_eq!(p.particle_count(), s.len(), "{p:?}");
        }
        // Too many to hold is a capacity error, not an overflow.
        let huge = TriangularPool {
            columns: u32::MAX,
            rows: u32::MAX,
            wall_layers: u32::MAX,
            side_rows: u32::MAX,
        };
        assert_eq!(huge.particle_count(), usize::MAX);
    });
}
