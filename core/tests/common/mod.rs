//! Shared helpers of the core's integration tests.
#![allow(dead_code)]
use mps_core::cases::{add_tank, PlateCase, Tank};
use mps_core::rigid::Body;
use mps_core::{BodySpec, Config, Domain, Kind, LinearSolverKind, Motion, Shape, Solver};

/// Runs `f` on a thread with a stack big enough for a solver by value.
pub fn big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(f)
        .expect("spawn")
        .join()
        .expect("test thread panicked")
}

/// xorshift64* pseudo-random numbers (deterministic).
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The paper's plate case at a quarter of its resolution (`l0` = 2.5 mm,
/// 40 x 40 fluid in a 4-layer tank, a 24 x 2 plate: 6 cm x 5 mm) at
/// `angle_deg`, its lowest particles `gap` (m) above the water.
pub fn small_plate(angle_deg: f32, gap: f32) -> PlateCase {
    let mut c = PlateCase::paper_square(angle_deg);
    c.config.kernel.l0 = 0.0025;
    c.tank = walled_tank(40, 40, 4);
    c.fluid_nx = 40;
    c.fluid_ny = 40;
    c.plate_nx = 24;
    c.plate_ny = 2;
    c.gap = gap;
    c
}

/// The default configuration at spacing `l0` (m) in the domain from
/// `(xmin, ymin)` to `(xmax, ymax)` (m).
pub fn config_in(l0: f32, (xmin, ymin): (f32, f32), (xmax, ymax): (f32, f32)) -> Config {
    let mut c = Config::default();
    c.kernel.l0 = l0;
    c.domain = Domain {
        xmin,
        ymin,
        xmax,
        ymax,
    };
    c
}

/// A tank `inner_width` wide with side walls `side_height` high (both in
/// `l0`), of `wall_layers` wall layers and no dummy layer.
pub fn walled_tank(inner_width: u32, side_height: u32, wall_layers: u32) -> Tank {
    Tank {
        inner_width,
        side_height,
        wall_layers,
        dummy_layers: 0,
    }
}

/// The body of `spec` as a solver would hold it before its first step:
/// `count` particles from index 0, at the spec's centre and angle, at rest
/// and unloaded.
pub fn body_at_rest(spec: BodySpec, count: usize) -> Body {
    Body {
        spec,
        start: 0,
        count,
        cx: spec.cx,
        cy: spec.cy,
        angle: spec.angle,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        fx: 0.0,
        fy: 0.0,
    }
}

/// The still-water tanks' configuration: the default scheme at `l0` = 1 cm,
/// `dt_max` 1 ms, the PPE solved by `solver`, the domain reaching `xmax` (m).
pub fn still_config(solver: LinearSolverKind, xmax: f32) -> Config {
    let mut c = config_in(0.01, (-0.055, -0.035), (xmax, 0.40));
    c.linear_solver.kind = solver;
    c.time.dt_max = 1.0e-3;
    c
}

/// Resets `s` to `cfg` and fills it with 20 x 20 still water (l0 = 1 cm) in
/// a tank of 3 wall layers, optionally with a 4 x 4 body of `density`
/// centred at mid-depth in place of fluid particles.
pub fn fill_still_tank<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    cfg: Config,
    body: Option<f32>,
) {
    s.reset(cfg).unwrap();
    let (bx0, bx1, by0, by1) = (8, 12, 8, 12);
    for j in 0..20 {
        for i in 0..20 {
            let inside = body.is_some() && i >= bx0 && i < bx1 && j >= by0 && j < by1;
            if !inside {
                s.add_particle(Kind::Fluid, i as f32 * 0.01, j as f32 * 0.01)
                    .unwrap();
            }
        }
    }
    add_tank(s, &walled_tank(20, 30, 3)).unwrap();
    if let Some(density) = body {
        s.add_body(rectangle(0.095, 0.095, 4, 4, Motion::Free { density }))
            .unwrap();
    }
}

/// An upright rectangular body of `nx` x `ny` particles centred at
/// `(cx, cy)` (m).
pub fn rectangle(cx: f32, cy: f32, nx: u16, ny: u16, motion: Motion) -> BodySpec {
    BodySpec {
        cx,
        cy,
        nx,
        ny,
        angle: 0.0,
        motion,
        shape: Shape::Rectangle,
    }
}
