//! Builders of the paper's two cases, so that every target (desktop harness,
//! firmware, regression tests) makes the identical initial state.
//!
//! Layouts (the paper gives sizes only in its figures; these hit its particle
//! counts exactly):
//! - **Block drop** (section 4.1, fig. 6): 50 cm x 50 cm of water, a 10 x 10
//!   block, a tank of inner width 50 `l0` with walls 3 layers thick (all wall
//!   particles, PPE unknowns, no dummies). [`BlockCase::paper`] lays the
//!   water and the tank on the triangular lattice of [`TriangularPool`]
//!   (47 columns, 54 rows of water, side walls 84 `l0` = 90 rows high):
//!   2511 fluid + 697 wall + 100 rigid = 3308. On the square lattice
//!   ([`BlockCase::paper_square`], side walls 90 `l0`): 2500 + 708 + 100 = 3308.
//! - **Plate entry** (section 4.2, fig. 9): `l0` = 1 mm, 100 x 100 fluid
//!   (10 cm deep), a 60 x 5 plate (6 cm x 5 mm, 3L = 6 cm of Table 1), a tank
//!   of inner width and side height 100 `l0` with walls 4 layers thick
//!   (all wall particles): 4 * 108 + 2 * 4 * 100 = 1232, in all
//!   10000 + 300 + 1232 = 11532.
//! - **Wedge entry** (a benchmark beyond the paper: the similarity flow of a
//!   symmetric wedge entering calm water at constant speed, Wagner 1932,
//!   Zhao & Faltinsen 1993): [`WedgeCase::standard`], `l0` = 1 mm, 240 x 120
//!   fluid, a tank of inner width 240 `l0` and side height 160 `l0` with 4
//!   wall layers, a wedge of 5 layers whose chine is about 50 `l0` from its
//!   keel (at 30 deg: 58 particles per face, 31 652 particles in all).
//!
//! Coordinates: the bottom-left fluid particle is at the origin; fluid
//! particles are at `(i l0, j l0)`; the tank's innermost wall layer is at
//! `x = -l0`, `x = W l0` and `y = -l0`. Particles are stored fluid first,
//! then the tank (bottom rows, then side columns), then the body.

use crate::config::{Config, Domain, LinearSolverKind};
use crate::error::{fits, require, Error, Param};
use crate::particles::Kind;
use crate::rigid::{BodySpec, Motion, Shape};
use crate::solver::Solver;
use core::ops::Range;

/// A case of water in a walled tank with one body in it (`BlockCase`,
/// `PlateCase`): its particle count, its pool and layout as inherent
/// methods, and its public builder `$build` (documented by the attributes
/// given). The case has `config`, `tank`, `fluid_nx`, `fluid_ny`, `gap`,
/// `headroom` and `packing`, the body's columns and rows in the fields
/// `$nx`, `$ny`, and three methods of its own: `check` (its parameters,
/// before the layout's), `body` (the body's spec and highest point over the
/// water) and `gauges` (its [`Gauges`]). `paper_square` is its `paper`
/// layout on the square lattice with side walls `$side` `l0` high.
macro_rules! water_and_body {
    (
        $case:ident($nx:ident, $ny:ident),
        $(#[$doc:meta])* fn $build:ident,
        $(#[$square_doc:meta])* fn paper_square($arg:ident: $t:ty), side walls $side:literal
    ) => {
        $(#[$doc])*
        pub fn $build<const N: usize, const M: usize>(
            s: &mut Solver<N, M>,
            c: &$case,
        ) -> Result<Built, Error> {
            c.check()?;
            let layout = c.layout();
            let w = layout.water(c.gap, c.headroom)?;
            let (spec, top) = c.body(&w);
            let body = layout.add(s, &w, top, c.headroom, spec)?;
            let gauges = c.gauges().add(s, body)?;
            Ok(Built::of(s, body, gauges))
        }

        impl $case {
            $(#[$square_doc])*
            pub fn paper_square($arg: $t) -> Self {
                Self::paper($arg).on_square($side)
            }

            /// Half the body's length and half its height (m): its
            /// reference point to its edge rows, `(n - 1) l0 / 2`.
            pub fn half_size(&self) -> (f32, f32) {
                let l0 = self.config.kernel.l0;
                let half = |n: u16| (n as f32 - 1.0) * 0.5 * l0;
                (half(self.$nx), half(self.$ny))
            }

            #[doc = concat!("The particles [`", stringify!($build), "`] adds.")]
            pub fn need(&self) -> Need {
                let (fluid, body) = ((self.fluid_nx, self.fluid_ny), (self.$nx, self.$ny));
                Need::of_water(&self.tank, fluid, self.pool(), body)
            }

            /// The triangular pool of [`Packing::Triangular`] (`None` for the
            /// square lattice): the water's `fluid_nx l0` by `fluid_ny l0` and
            /// the walls' `side_height l0` in lattice columns and rows,
            /// rounded (see [`TriangularPool::covering`]).
            pub fn pool(&self) -> Option<TriangularPool> {
                let fluid = (self.fluid_nx, self.fluid_ny);
                self.packing.pool(self.config.kernel.l0, fluid, &self.tank)
            }

            /// The water and the tank on the lattice of the case's packing,
            /// for the builder.
            fn layout(&self) -> Layout<'_> {
                Layout {
                    config: &self.config,
                    tank: &self.tank,
                    fluid: (self.fluid_nx, self.fluid_ny),
                    pool: self.pool(),
                }
            }

            /// The same layout on the square lattice, side walls
            /// `side_height` `l0` high (what `paper_square` makes of `paper`).
            fn on_square(mut self, side_height: u32) -> Self {
                self.packing = Packing::Square;
                self.tank.side_height = side_height;
                self
            }
        }
    };
}

mod block;
mod dam_break;
mod hydrostatic;
mod plate;
mod triangular;
mod wedge;

pub use block::*;
pub use dam_break::*;
pub use hydrostatic::*;
pub use plate::*;
pub use triangular::*;
pub use wedge::*;

/// A rectangular open tank of wall and dummy layers around the fluid region.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Tank {
    /// Inner width in `l0` (fluid columns that fit).
    pub inner_width: u32,
    /// Height of the side walls above the bottom, in `l0` (rows).
    pub side_height: u32,
    /// Wall layers (PPE unknowns), innermost first.
    pub wall_layers: u32,
    /// Dummy layers behind them.
    pub dummy_layers: u32,
}

impl Tank {
    /// Particles the tank needs (`usize::MAX` when that overflows, which no
    /// capacity holds).
    pub fn particle_count(&self) -> usize {
        let l = self.wall_layers as u64 + self.dummy_layers as u64;
        let (w, h) = (self.inner_width as u64, self.side_height as u64);
        let n = l
            .checked_mul(w + 2 * l)
            .and_then(|b| (2 * l).checked_mul(h).and_then(|s| b.checked_add(s)));
        n.and_then(|n| usize::try_from(n).ok())
            .unwrap_or(usize::MAX)
    }
}

/// The particles a case's layout needs, known before it is built: what a
/// front end checks against a capacity, and picks a capacity by. Each part
/// saturates at `u64::MAX` (which no capacity holds) instead of wrapping.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Need {
    /// Fluid particles.
    pub fluid: u64,
    /// Wall and dummy particles of the tank ([`Tank::particle_count`]).
    pub tank: u64,
    /// Rigid-body particles.
    pub body: u64,
}

impl Need {
    fn of(tank: &Tank, fluid: (u32, u32), body: (u16, u16)) -> Need {
        Need::with_body(tank, fluid, body.0 as u64 * body.1 as u64)
    }

    /// The square lattice's water and tank (`pool` `None`) or the pool's,
    /// with a body of `body` particles.
    fn of_water(
        tank: &Tank,
        fluid: (u32, u32),
        pool: Option<TriangularPool>,
        body: (u16, u16),
    ) -> Need {
        match pool {
            None => Need::of(tank, fluid, body),
            Some(p) => p.need(body.0 as u64 * body.1 as u64),
        }
    }

    /// With the body's particle count given (a wedge has two faces).
    fn with_body(tank: &Tank, fluid: (u32, u32), body: u64) -> Need {
        Need {
            fluid: fluid.0 as u64 * fluid.1 as u64,
            tank: tank.particle_count() as u64,
            body,
        }
    }

    /// All particles.
    pub fn total(&self) -> u64 {
        self.fluid
            .saturating_add(self.tank)
            .saturating_add(self.body)
    }
}

/// Particle counts of a built case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Counts {
    /// Fluid particles.
    pub fluid: usize,
    /// Rigid-body particles.
    pub rigid: usize,
    /// Wall particles.
    pub wall: usize,
    /// Dummy particles.
    pub dummy: usize,
}

impl Counts {
    /// All particles.
    pub fn total(&self) -> usize {
        self.fluid + self.rigid + self.wall + self.dummy
    }
    /// Counts of a solver's particles.
    pub fn of<const N: usize, const M: usize>(s: &Solver<N, M>) -> Counts {
        Counts {
            fluid: s.count(Kind::Fluid),
            rigid: s.count(Kind::Rigid),
            wall: s.count(Kind::Wall),
            dummy: s.count(Kind::Dummy),
        }
    }
}

/// Adds the tank's particles (bottom rows, then the left and right columns).
pub fn add_tank<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    t: &Tank,
) -> Result<(), Error> {
    require(t.wall_layers != 0, Param::TankWallLayers, "must be >= 1")?;
    require(t.inner_width != 0, Param::TankInnerWidth, "must be >= 1")?;
    room(s, t.particle_count())?;
    let l0 = s.config().kernel.l0;
    let l = t.wall_layers as i64 + t.dummy_layers as i64;
    let w = t.inner_width as i64;
    let kind_of = |layer: i64| {
        if layer <= t.wall_layers as i64 {
            Kind::Wall
        } else {
            Kind::Dummy
        }
    };
    // Bottom: rows y = -1 .. -l, columns -l .. w + l - 1.
    for jy in 1..=l {
        for ix in -l..w + l {
            let ox = if ix < 0 {
                -ix
            } else if ix >= w {
                ix - w + 1
            } else {
                0
            };
            let layer = ox.max(jy);
            s.add_particle(kind_of(layer), ix as f32 * l0, -(jy as f32) * l0)?;
        }
    }
    // Sides: rows 0 .. side_height - 1.
    for jy in 0..t.side_height as i64 {
        for layer in 1..=l {
            s.add_particle(kind_of(layer), -(layer as f32) * l0, jy as f32 * l0)?;
            s.add_particle(kind_of(layer), (w - 1 + layer) as f32 * l0, jy as f32 * l0)?;
        }
    }
    Ok(())
}

/// Result of a builder: the counts, the body and its gauges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Built {
    /// Particle counts.
    pub counts: Counts,
    /// Index of the body.
    pub body: usize,
    /// Gauges added (indices `0..gauges`).
    pub gauges: usize,
}

impl Built {
    /// The counts of `s` once its case is built, with `body` and its
    /// `gauges`.
    fn of<const N: usize, const M: usize>(s: &Solver<N, M>, body: usize, gauges: usize) -> Built {
        Built {
            counts: Counts::of(s),
            body,
            gauges,
        }
    }
}

/// The configuration of every shipped case: the default scheme at spacing
/// `l0` (m) and step cap `dt_max` (s), solved with the two-level
/// preconditioner (`pcg_coarse`, as in every case file).
fn case_config(l0: f32, dt_max: f32) -> Config {
    let mut c = Config::default();
    c.kernel.l0 = l0;
    c.time.dt_max = dt_max;
    c.linear_solver.kind = LinearSolverKind::PcgCoarse;
    c
}

fn tank_domain(l0: f32, t: &Tank, top: f32) -> Domain {
    // In f32: the layer counts are u32 a caller may set to anything.
    let layers = t.wall_layers as f32 + t.dummy_layers as f32;
    lattice_domain(l0, l0, layers, t.inner_width, top)
}

/// The domain around `columns` of water between walls of `l` lattice
/// columns (steps `dx`) and under it `l` rows (steps `dy`), up to
/// `top`: half a step (two and a half at the sides) beyond the outermost
/// layer, so no lattice particle sits on the domain edge.
fn lattice_domain(dx: f32, dy: f32, l: f32, columns: u32, top: f32) -> Domain {
    Domain {
        xmin: -(l + 2.5) * dx,
        ymin: -(l + 0.5) * dy,
        xmax: (columns as f32 - 1.0 + l + 2.5) * dx,
        ymax: top,
    }
}

/// Where a case's water and tank lie, on either lattice: the lattice's
/// column and row steps, its columns, the layers around the water, the top
/// fluid row's height and the side walls' top (m).
struct Water {
    dx: f32,
    dy: f32,
    columns: u32,
    layers: f32,
    top_fluid: f32,
    wall_top: f32,
}

impl Water {
    /// The square lattice's layout (`pool` `None`) or the pool's; a pool
    /// needs no dummy layers and fluid columns that fill the tank.
    fn of(
        l0: f32,
        t: &Tank,
        (fluid_nx, fluid_ny): (u32, u32),
        pool: Option<TriangularPool>,
    ) -> Result<Water, Error> {
        Ok(match pool {
            None => Water {
                dx: l0,
                dy: l0,
                columns: t.inner_width,
                // In f32: the layer counts are u32 a caller may set to anything.
                layers: t.wall_layers as f32 + t.dummy_layers as f32,
                top_fluid: (fluid_ny as f32 - 1.0) * l0,
                wall_top: t.side_height as f32 * l0,
            },
            Some(p) => {
                require(
                    t.dummy_layers == 0 && fluid_nx == t.inner_width,
                    Param::TriangularPool,
                    "needs no dummy layers and fluid columns filling the tank",
                )?;
                let (dx, dy) = TriangularPool::spacing(l0);
                Water {
                    dx,
                    dy,
                    columns: p.columns,
                    layers: p.wall_layers as f32,
                    top_fluid: (p.rows as f32 - 1.0) * dy,
                    wall_top: p.side_rows as f32 * dy,
                }
            }
        })
    }
    /// The domain up to `top` (see [`lattice_domain`]).
    fn domain(&self, top: f32) -> Domain {
        lattice_domain(self.dx, self.dy, self.layers, self.columns, top)
    }
    /// The centre line of the water (m).
    fn centre(&self) -> f32 {
        (self.columns as f32 - 1.0) * 0.5 * self.dx
    }
}

/// [`Error::CapacityExceeded`] unless `count` more particles fit in `s`.
fn room<const N: usize, const M: usize>(s: &Solver<N, M>, count: usize) -> Result<(), Error> {
    fits(s.len().saturating_add(count) <= N, "particles", N)
}

/// Resets `s` with `config` on the domain of `tank` up to `top` (m), then
/// adds the square lattice's water (`fluid` columns and rows) and the tank.
fn square_water<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    config: &Config,
    tank: &Tank,
    fluid: (u32, u32),
    top: f32,
) -> Result<(), Error> {
    let mut cfg = *config;
    cfg.domain = tank_domain(config.kernel.l0, tank, top);
    s.reset(cfg)?;
    add_water(s, tank, fluid, None)
}

/// Adds the water and its tank: the square lattice's rectangle and tank, or
/// the pool.
fn add_water<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    t: &Tank,
    fluid: (u32, u32),
    pool: Option<TriangularPool>,
) -> Result<(), Error> {
    match pool {
        None => {
            s.add_rect(Kind::Fluid, 0.0, 0.0, fluid.0, fluid.1)?;
            add_tank(s, t)
        }
        Some(p) => add_triangular_pool(s, &p),
    }
}

/// The water and tank of a block or plate case on the lattice of its
/// packing: what their builders share.
struct Layout<'a> {
    config: &'a Config,
    tank: &'a Tank,
    fluid: (u32, u32),
    pool: Option<TriangularPool>,
}

impl Layout<'_> {
    /// Where the water lies, once the case's `gap` and `headroom` pass
    /// [`check_layout`].
    fn water(&self, gap: f32, headroom: f32) -> Result<Water, Error> {
        check_layout(gap, headroom, self.fluid.0, self.tank)?;
        Water::of(self.config.kernel.l0, self.tank, self.fluid, self.pool)
    }

    /// Resets `s` with the case's configuration on the domain of `w` up to
    /// `headroom` above the body (its highest particle at `body_top`) or
    /// the walls, whichever is higher; adds the water, the tank and the
    /// body `spec`, and returns the body's index.
    fn add<const N: usize, const M: usize>(
        &self,
        s: &mut Solver<N, M>,
        w: &Water,
        body_top: f32,
        headroom: f32,
        spec: BodySpec,
    ) -> Result<usize, Error> {
        let top = maxf_(w.wall_top, body_top + self.config.kernel.l0) + headroom;
        let mut cfg = *self.config;
        cfg.domain = w.domain(top);
        s.reset(cfg)?;
        add_water(s, self.tank, self.fluid, self.pool)?;
        s.add_body(spec)
    }
}

/// A case's gauges on its body, in the body frame (m): what its builder
/// adds once the body is in place.
enum Gauges {
    /// One point gauge at `(x, y)`: the mean pressure of the body particles
    /// nearest it (see [`crate::gauge`]), its transducer reading the same.
    Point(f32, f32),
    /// Transducers at `xs` along the line `y`, with a sensing face `face`
    /// (m) and a time constant `tau` (s) (see [`crate::gauge`]).
    Transducers {
        xs: [f32; 3],
        y: f32,
        face: f32,
        tau: f32,
        sensor: crate::gauge::Sensor,
    },
}

impl Gauges {
    /// Adds them on `body`; returns how many.
    fn add<const N: usize, const M: usize>(
        &self,
        s: &mut Solver<N, M>,
        body: usize,
    ) -> Result<usize, Error> {
        match *self {
            Gauges::Point(x, y) => {
                s.add_gauge(body, x, y)?;
                Ok(1)
            }
            Gauges::Transducers {
                xs,
                y,
                face,
                tau,
                sensor,
            } => {
                for x in xs {
                    let g = s.add_transducer(body, x, y, face, tau)?;
                    s.set_sensor(g, sensor)?;
                }
                Ok(xs.len())
            }
        }
    }
}

/// The motion of a forced entry: straight down at `velocity` (m/s).
fn entry(velocity: f32) -> Motion {
    Motion::Forced {
        vx: 0.0,
        vy: -velocity,
    }
}

/// The checks the block and the plate layouts share: gap and headroom
/// finite and >= 0, the fluid no wider than the tank.
fn check_layout(gap: f32, headroom: f32, fluid_nx: u32, tank: &Tank) -> Result<(), Error> {
    require(gap.is_finite() && gap >= 0.0, Param::Gap, "must be >= 0")?;
    require(
        headroom.is_finite() && headroom >= 0.0,
        Param::Headroom,
        "must be >= 0",
    )?;
    require(
        fluid_nx <= tank.inner_width,
        Param::FluidNx,
        "wider than the tank",
    )
}

/// A finite value `> 0`, else the [`Error::InvalidParameter`] naming `name`
/// ("must be > 0"): a body's density, an entry's velocity.
fn require_positive(v: f32, name: Param) -> Result<(), Error> {
    require(v.is_finite() && v > 0.0, name, "must be > 0")
}

fn maxf_(a: f32, b: f32) -> f32 {
    crate::math::maxf(a, b)
}
