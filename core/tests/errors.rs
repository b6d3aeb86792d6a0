//! Every bad input gives its typed error, never a panic.
mod common;
use common::{big_stack, body_at_rest, config_in, rectangle};
use mps_core::config::{Collision, PpeOperator, Shifting, SurfaceTest};
use mps_core::rigid::Kinematics;
use mps_core::{Config, Error, Field, Kind, Motion, Param, Solver};

type S = Solver<256, 4096>;

fn base() -> Config {
    config_in(0.01, (-0.1, -0.1), (0.2, 0.2))
}

/// The parameter's `Display`: a case-file key (`time.courant`) for a
/// [`Config`] field, the builder's name for another.
fn name_of(e: Error) -> String {
    match e {
        Error::InvalidParameter { name, .. } => name.to_string(),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

/// One bad edit of a valid configuration.
type Edit = Box<dyn Fn(&mut Config) + Send>;

#[test]
fn each_bad_parameter_is_named() {
    let nan = f32::NAN;
    let cases: Vec<(&str, Edit)> = vec![
        ("kernel.l0_m", Box::new(|c| c.kernel.l0 = 0.0)),
        ("kernel.l0_m", Box::new(move |c| c.kernel.l0 = nan)),
        ("kernel.re_small_l0", Box::new(|c| c.kernel.re_small = 0.0)),
        ("kernel.re_small_l0", Box::new(|c| c.kernel.re_small = -2.1)),
        ("kernel.re_lap_l0", Box::new(|c| c.kernel.re_lap = 1.0)),
        (
            "kernel.re_lap_l0",
            Box::new(|c| c.kernel.re_lap = f32::INFINITY),
        ),
        ("surface.beta", Box::new(|c| c.surface.beta = 0.0)),
        ("surface.beta", Box::new(|c| c.surface.beta = 1.0)),
        ("time.courant", Box::new(|c| c.time.courant = 0.0)),
        ("time.courant", Box::new(|c| c.time.courant = 1.5)),
        ("time.dt_max_s", Box::new(|c| c.time.dt_max = -1e-3)),
        (
            "physics.water_density_kg_m3",
            Box::new(|c| c.physics.rho = 0.0),
        ),
        (
            "physics.gravity_x_m_s2",
            Box::new(move |c| c.physics.gx = nan),
        ),
        (
            "physics.gravity_y_m_s2",
            Box::new(|c| c.physics.gy = f32::INFINITY),
        ),
        ("physics.viscosity_m2_s", Box::new(|c| c.physics.nu = -1.0)),
        (
            "linear_solver.tolerance",
            Box::new(|c| c.linear_solver.tolerance = 0.0),
        ),
        (
            "linear_solver.tolerance",
            Box::new(|c| c.linear_solver.tolerance = 1.0),
        ),
        (
            "linear_solver.max_iterations",
            Box::new(|c| c.linear_solver.max_iterations = 0),
        ),
        (
            "pressure.source.*.relaxation",
            Box::new(|c| c.pressure.source.set_relaxation(0.0)),
        ),
        (
            "pressure.source.*.relaxation",
            Box::new(|c| c.pressure.source.set_relaxation(2.0)),
        ),
        (
            "pressure.compressibility_per_pa",
            Box::new(|c| c.pressure.compressibility = -1e-9),
        ),
        (
            "collision.distance_l0",
            Box::new(|c| {
                c.collision = Some(Collision {
                    distance: 1.5,
                    restitution: 0.2,
                })
            }),
        ),
        (
            "collision.restitution",
            Box::new(|c| {
                c.collision = Some(Collision {
                    distance: 0.5,
                    restitution: -0.1,
                })
            }),
        ),
        (
            "time.body_courant",
            Box::new(|c| c.time.body_courant = -0.1),
        ),
        ("time.body_courant", Box::new(|c| c.time.body_courant = 2.0)),
        (
            "pressure.source.divergence.density_time_s",
            Box::new(|c| c.pressure.source.set_density_time(-1e-3)),
        ),
        (
            "pressure.source.divergence.density_time_s",
            Box::new(move |c| c.pressure.source.set_density_time(nan)),
        ),
        (
            "pressure.operator.projection.blend",
            Box::new(|c| c.pressure.operator = PpeOperator::Projection { blend: 1.5 }),
        ),
        (
            "surface.test.distribution.threshold_l0",
            Box::new(|c| c.surface.test = SurfaceTest::Distribution { threshold: 0.0 }),
        ),
        (
            "shifting.coefficient",
            Box::new(|c| c.shifting = Some(Shifting { coefficient: 0.9 })),
        ),
        ("domain.xmax", Box::new(|c| c.domain.xmax = c.domain.xmin)),
        ("domain.ymax", Box::new(|c| c.domain.ymax = -1.0)),
        ("domain.xmin", Box::new(move |c| c.domain.xmin = nan)),
    ];
    big_stack(move || {
        let mut s: Box<S> = Box::new(S::new());
        for (want, f) in &cases {
            let mut c = base();
            f(&mut c);
            assert_eq!(name_of(c.validate().unwrap_err()), *want);
            // reset() validates too and leaves the solver unconfigured.
            assert_eq!(name_of(s.reset(c).unwrap_err()), *want);
            assert_eq!(s.step().unwrap_err(), Error::NotConfigured);
        }
        println!("{} bad parameters each rejected by name", cases.len());
    });
}

#[test]
fn capacity_errors() {
    big_stack(|| {
        let mut s: Box<S> = Box::new(S::new());
        s.reset(base()).unwrap();
        assert!(matches!(
            s.add_rect(Kind::Fluid, 0.0, 0.0, 20, 20),
            Err(Error::CapacityExceeded {
                what: "particles",
                capacity: 256
            })
        ));
        // Bodies.
        for k in 0..mps_core::MAX_BODIES {
            s.add_body(rectangle(
                0.01 * k as f32,
                0.1,
                1,
                1,
                Motion::Free { density: 500.0 },
            ))
            .unwrap();
        }
        let e = s.add_body(rectangle(0.0, 0.0, 1, 1, Motion::Free { density: 500.0 }));
        assert!(matches!(
            e,
            Err(Error::CapacityExceeded { what: "bodies", .. })
        ));
        // Gauges.
        for _ in 0..mps_core::MAX_GAUGES {
            s.add_gauge(0, 0.0, 0.0).unwrap();
        }
        assert!(matches!(
            s.add_gauge(0, 0.0, 0.0),
            Err(Error::CapacityExceeded { what: "gauges", .. })
        ));
        // A sensor for a gauge that does not exist.
        assert!(matches!(
            s.set_sensor(mps_core::MAX_GAUGES, mps_core::gauge::Sensor::Traction),
            Err(Error::UnknownGauge { gauge }) if gauge == mps_core::MAX_GAUGES
        ));
        // Grid cells: a domain too large for 255 cells.
        let mut c = base();
        c.domain.xmax = 10.0;
        assert!(matches!(
            s.reset(c),
            Err(Error::CapacityExceeded {
                what: "grid cells",
                ..
            })
        ));
        // Matrix entries: a dense block of water with a tiny entry budget.
        let mut t: Box<Solver<256, 64>> = Box::new(Solver::new());
        t.reset(base()).unwrap();
        t.add_rect(Kind::Fluid, 0.0, 0.0, 10, 10).unwrap();
        t.add_rect(Kind::Wall, 0.0, -0.01, 10, 1).unwrap();
        assert!(matches!(
            t.step(),
            Err(Error::CapacityExceeded {
                what: "matrix entries",
                capacity: 64
            })
        ));
    });
}

#[test]
fn domain_body_and_finite_errors() {
    big_stack(|| {
        let mut s: Box<S> = Box::new(S::new());
        assert_eq!(
            s.add_particle(Kind::Fluid, 0.0, 0.0),
            Err(Error::NotConfigured)
        );
        s.reset(base()).unwrap();
        assert_eq!(
            s.add_particle(Kind::Fluid, 1.0, 0.0),
            Err(Error::OutOfDomain { particle: 0 })
        );
        assert!(matches!(
            s.add_particle(Kind::Rigid, 0.0, 0.0),
            Err(Error::InvalidParameter {
                name: Param::Kind,
                ..
            })
        ));
        assert_eq!(
            s.add_gauge(3, 0.0, 0.0),
            Err(Error::UnknownBody { body: 3 })
        );
        let e = s.add_body(rectangle(0.0, 0.0, 2, 2, Motion::Free { density: -1.0 }));
        assert_eq!(name_of(e.unwrap_err()), "body density");
        let e = s.add_body(rectangle(0.0, 0.0, 0, 2, Motion::Free { density: 1.0 }));
        assert_eq!(name_of(e.unwrap_err()), "body size");
        let e = s.add_body(rectangle(0.19, 0.0, 4, 2, Motion::Free { density: 1.0 }));
        assert!(matches!(e, Err(Error::OutOfDomain { .. })));
        assert_eq!(s.len(), 0, "a rejected body leaves no particles");
        // A forced body driven out of the domain.
        let b = s
            .add_body(rectangle(
                0.1,
                0.0,
                2,
                2,
                Motion::Forced { vx: 50.0, vy: 0.0 },
            ))
            .unwrap();
        assert_eq!(
            name_of(s.add_gauge(b, 1.0, 1.0).unwrap_err()),
            "gauge position"
        );
        // A transducer needs a finite face and time constant, and a face
        // that covers a particle of the gauge's row.
        assert_eq!(
            name_of(s.add_transducer(b, 0.0, 0.0, -1.0, 0.0).unwrap_err()),
            "gauge face"
        );
        assert_eq!(
            name_of(s.add_transducer(b, 0.0, 0.0, 0.005, f32::NAN).unwrap_err()),
            "gauge time constant"
        );
        let mut err = None;
        for _ in 0..100 {
            if let Err(e) = s.step() {
                err = Some(e);
                break;
            }
        }
        assert!(matches!(err, Some(Error::OutOfDomain { .. })), "{err:?}");
        // Non-finite velocity.
        s.reset(base()).unwrap();
        s.add_rect(Kind::Fluid, 0.0, 0.0, 3, 3).unwrap();
        s.set_velocity(4, f32::INFINITY, 0.0).unwrap();
        let e = s.step().unwrap_err();
        assert_eq!(
            e,
            Error::NonFinite {
                step: 0,
                particle: 4,
                field: Field::U
            }
        );
        s.reset(base()).unwrap();
        s.add_rect(Kind::Fluid, 0.0, 0.0, 3, 3).unwrap();
        s.set_velocity(4, 0.0, f32::NAN).unwrap();
        let e = s.step().unwrap_err();
        assert_eq!(
            e,
            Error::NonFinite {
                step: 0,
                particle: 4,
                field: Field::V
            }
        );
        assert!(s.set_velocity(99, 0.0, 0.0).is_err());
    });
}

#[test]
fn unconverged_solve_is_flagged_or_an_error() {
    big_stack(|| {
        let mut s: Box<S> = Box::new(S::new());
        let mut c = base();
        c.linear_solver.max_iterations = 1;
        c.linear_solver.tolerance = 1e-9;
        s.reset(c).unwrap();
        s.add_rect(Kind::Fluid, 0.0, 0.0, 8, 8).unwrap();
        s.add_rect(Kind::Wall, -0.02, -0.01, 12, 1).unwrap();
        s.add_rect(Kind::Dummy, -0.02, -0.02, 12, 2).unwrap();
        let r = s.step().unwrap();
        assert!(!r.converged && r.iterations == 1, "{r:?}");
        c.linear_solver.require_convergence = true;
        s.reset(c).unwrap();
        s.add_rect(Kind::Fluid, 0.0, 0.0, 8, 8).unwrap();
        s.add_rect(Kind::Wall, -0.02, -0.01, 12, 1).unwrap();
        s.add_rect(Kind::Dummy, -0.02, -0.02, 12, 2).unwrap();
        let mut got = None;
        for _ in 0..5 {
            if let Err(e) = s.step() {
                got = Some(e);
                break;
            }
        }
        assert!(
            matches!(got, Some(Error::SolverNotConverged { iterations: 1, .. })),
            "{got:?}"
        );
    });
}

#[test]
fn matrix_rows_out_of_order_or_over_capacity_are_errors() {
    use mps_core::ppe::{Csr, Operator};
    // 3 rows, 6 slots: row 0 with one entry takes 3 slots (header, entry,
    // trailer), row 1 with none takes 2, row 2 with one more entry needs 3.
    let mut a: Csr<3, 6> = Csr::new();
    a.clear(3);
    assert_eq!(
        a.end_row(1, 1.0, 1.0),
        Err(Error::InvalidParameter {
            name: Param::Row,
            reason: "rows must be closed in order 0, 1, ... within the capacity",
        })
    );
    a.push(1, 0.5).unwrap();
    a.end_row(0, 1.5, 1.0).unwrap();
    a.end_row(1, 2.0, 2.0).unwrap();
    assert_eq!(a.slots(), 5);
    assert_eq!(a.rem(0), Some(1.0));
    assert_eq!(a.rem(1), Some(2.0));
    assert_eq!(
        a.push(0, 0.5),
        Err(Error::CapacityExceeded {
            what: "matrix entries",
            capacity: 6,
        })
    );
    // A row past the row capacity.
    let mut b: Csr<1, 8> = Csr::new();
    b.clear(1);
    b.end_row(0, 1.0, 1.0).unwrap();
    assert!(matches!(
        b.end_row(1, 1.0, 1.0),
        Err(Error::InvalidParameter {
            name: Param::Row,
            ..
        })
    ));
    // What was built stays a valid operator: y = A x with A = [[1.5, -0.5], [0, 2]]
    // restricted to its closed rows (row 1 has no entries; c_1 = 2).
    let (x, mut y) = ([1.0f32, 2.0, 0.0], [0.0f32; 3]);
    a.apply(&x, &mut y);
    assert_eq!(&y[..2], &[1.0 * 1.0 + 0.5 * (1.0 - 2.0), 2.0 * 2.0]);
}

/// A step the f32 clock cannot register is a typed error, not a loop that
/// never ends; `step_within` caps the step so that a run ends on time.
#[test]
fn stalled_clock_and_capped_step() {
    big_stack(|| {
        // dt_max 1e-12 s once the clock reads 1e-4 s: 1e-4 + 1e-12 == 1e-4.
        let mut s: Box<S> = Box::new(S::new());
        s.reset({
            let mut c = base();
            c.time.dt_max = 1.0e-4;
            c
        })
        .unwrap();
        for k in 0..4 {
            s.add_particle(Kind::Fluid, 0.01 * k as f32, 0.0).unwrap();
        }
        s.step().unwrap();
        assert_eq!(s.time(), 1.0e-4);
        let before = s.particles().y[0];
        let e = s.step_within(1.0e-12).unwrap_err();
        assert!(
            matches!(e, Error::Stalled { step: 1, dt, .. } if dt == 1.0e-12),
            "{e:?}"
        );
        assert_eq!(s.steps(), 1, "a stalled step changes nothing");
        assert_eq!(s.particles().y[0], before);
        // A cap above the scheme's step leaves it; one below sets it.
        let r = s.step_within(1.0).unwrap();
        assert_eq!(r.dt, 1.0e-4);
        let r = s.step_within(2.5e-5).unwrap();
        assert_eq!(r.dt, 2.5e-5);
        // Not a positive finite cap: ignored.
        for cap in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert_eq!(s.step_within(cap).unwrap().dt, 1.0e-4);
        }
    });
}

/// The panics the robustness issue (10) found, each now a value or a typed
/// error: the grid of a solver never reset, indices past the capacity,
/// short slices, a body with no columns, NaN in fixed point, and layouts
/// whose counts overflow.
#[test]
fn former_panics_are_values_or_errors() {
    use mps_core::cases::{add_tank, build_hydrostatic, HydrostaticCase, Tank};
    use mps_core::grid::{Grid, NO_CELL};
    use mps_core::kernel::weight;
    use mps_core::particles::Particles;
    use mps_core::scalar::{Fix, Scalar};
    big_stack(|| {
        // Grid never configured, and indices past its capacity.
        let mut g: Box<Grid<16>> = Box::new(Grid::new());
        assert_eq!(g.runs(0, 1).1, 0);
        assert_eq!(g.cell_of(999), NO_CELL);
        assert_eq!(g.sorted(999), usize::MAX);
        g.configure(0.0, 0.0, 1.0, 1.0, 0.5).unwrap();
        g.bin(&[0.1], &[0.1], 10, |_| true, |_| {});
        assert_ne!(g.cell_of(0), NO_CELL);
        assert_eq!(g.runs(1_000, 1).1, 0);
        let p: Box<Particles<4>> = Box::new(Particles::new());
        assert!(!p.active(999));
        // A body with no columns.
        let spec = rectangle(0.0, 0.0, 0, 3, Motion::Free { density: 1.0 });
        let b = body_at_rest(spec, 3);
        assert!(b.local(2, 0.01).1.is_finite());
        let mut b2 = b;
        let (mut x, mut y, mut u, mut v) = ([0.0f32; 1], [0.0f32; 1], [0.0f32; 1], [0.0f32; 1]);
        b2.project(
            0.01,
            1e-3,
            &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v),
        );
        // NaN in fixed point.
        assert_eq!(<Fix as Scalar>::from_f32(f32::NAN), Fix::ZERO);
        let _ = weight::<Fix>(Fix::from_f32(f32::NAN), Fix::from_f32(2.1));
        // Counts that overflow: a capacity error, not a wrapped tank.
        let mut s: Box<S> = Box::new(S::new());
        s.reset(base()).unwrap();
        let t = Tank {
            inner_width: 10,
            side_height: 10,
            wall_layers: u32::MAX,
            dummy_layers: u32::MAX,
        };
        assert!(matches!(
            add_tank(&mut *s, &t),
            Err(Error::CapacityExceeded { .. })
        ));
        assert_eq!(s.len(), 0);
        let mut h = HydrostaticCase::standard();
        h.wall_layers = u32::MAX;
        h.dummy_layers = u32::MAX;
        assert!(build_hydrostatic(&mut *s, &h).is_err());
        let mut plate = mps_core::cases::PlateCase::paper(2.0);
        plate.tank.wall_layers = u32::MAX;
        assert!(mps_core::cases::build_plate(&mut *s, &plate).is_err());
        let mut block = mps_core::cases::BlockCase::paper(1000.0);
        block.tank.wall_layers = u32::MAX;
        block.tank.dummy_layers = u32::MAX;
        assert!(mps_core::cases::build_block(&mut *s, &block).is_err());
        s.reset(base()).unwrap();
        assert!(matches!(
            s.add_rect(Kind::Fluid, 0.0, 0.0, u32::MAX, u32::MAX),
            Err(Error::CapacityExceeded { .. })
        ));
    });
}
