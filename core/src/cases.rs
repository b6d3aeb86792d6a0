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
//!   ([`Packing::Square`], side walls 90 `l0`): 2500 + 708 + 100 = 3308.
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
use crate::error::{Error, Param};
use crate::particles::Kind;
use crate::rigid::{BodySpec, Motion, Shape};
use crate::solver::Solver;
use core::ops::Range;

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
    /// Particles the tank needs.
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
    if t.wall_layers == 0 {
        return Err(Error::InvalidParameter {
            name: Param::TankWallLayers,
            reason: "must be >= 1",
        });
    }
    if t.inner_width == 0 {
        return Err(Error::InvalidParameter {
            name: Param::TankInnerWidth,
            reason: "must be >= 1",
        });
    }
    let need = s.len().saturating_add(t.particle_count());
    if need > N {
        return Err(Error::CapacityExceeded {
            what: "particles",
            capacity: N,
        });
    }
    let l0 = s.config().l0;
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

/// Still water and its tank on one **triangular** lattice.
///
/// A square start lattice is not a stable arrangement for the pairwise
/// gradient (the pair forces are central and repulsive, so the lattice has
/// no shear stiffness): under gravity it rearranges once, within the first
/// tenths of a second, and the largest speed of still water reaches 14 % of
/// `sqrt(g h)` (docs/impact-physics.md). The triangular lattice is the
/// stable one. Rows are `dy = dx sqrt(3)/2` apart and odd rows are shifted
/// by `dx/2`, with `dx = l0 sqrt(2/sqrt(3))` so that each particle has the
/// area `l0^2` of the square lattice (the same mass per particle; the
/// number density of the interior differs from the square lattice's `n0`
/// by -0.7 % at `re` = 2.1 `l0`). The walls continue the same lattice, so
/// the water meets no lattice mismatch at the walls.
///
/// Row `j` (from 0 at the bottom fluid row) has `columns` particles when `j`
/// is even (`x = i dx`) and `columns - 1` when odd (`x = (i + 1/2) dx`), so
/// the pool is mirror-symmetric about `x = (columns - 1) dx / 2`; the walls
/// take `wall_layers` lattice columns on each side and `wall_layers` rows
/// under the water, up to `side_rows` rows above the bottom fluid row.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TriangularPool {
    /// Fluid particles in an even row.
    pub columns: u32,
    /// Fluid rows.
    pub rows: u32,
    /// Wall layers (lattice columns on each side, rows below).
    pub wall_layers: u32,
    /// Rows of the side walls, counted from the bottom fluid row.
    pub side_rows: u32,
}

impl TriangularPool {
    /// Column and row spacing `(dx, dy)` (m) for the particle spacing `l0`.
    pub fn spacing(l0: f32) -> (f32, f32) {
        let dx = l0 * crate::math::sqrtf(2.0 / crate::math::sqrtf(3.0));
        (dx, dx * crate::math::sqrtf(3.0) * 0.5)
    }
    /// Fluid and wall particles (`usize::MAX` when that overflows): rows
    /// below and beside the water are full (`n_j + 2 l`, `n_j = columns`
    /// or `columns - 1` in odd rows), rows above it have the two walls.
    pub fn particle_count(&self) -> usize {
        let l = self.wall_layers as u64;
        let rows = self.rows.min(self.side_rows) as u64;
        let full = l + rows;
        // Odd rows among j = -l .. rows - 1: their parity is that of j.
        let odd = |a: i64, b: i64| -> u64 {
            let below = |x: i64| x.div_euclid(2);
            (below(b) - below(a)) as u64
        };
        let odd_full = odd(-(l as i64), rows as i64);
        let c = self.columns as u64;
        let n = full
            .checked_mul(c + 2 * l)
            .and_then(|v| v.checked_sub(odd_full))
            .and_then(|v| {
                let above = (self.side_rows as u64).saturating_sub(rows);
                (2 * l).checked_mul(above).and_then(|w| v.checked_add(w))
            });
        n.and_then(|n| usize::try_from(n).ok())
            .unwrap_or(usize::MAX)
    }
    /// Fluid particles (rows alternate `columns` and `columns - 1`).
    pub fn fluid_count(&self) -> usize {
        let (c, r) = (self.columns as u64, self.rows as u64);
        (c * r)
            .checked_sub(r / 2)
            .and_then(|n| usize::try_from(n).ok())
            .unwrap_or(usize::MAX)
    }
    /// Depth of the bottom fluid row under the surface (m): the surface is
    /// half a row above the top row.
    pub fn head(&self, l0: f32) -> f32 {
        (self.rows as f32 - 0.5) * Self::spacing(l0).1
    }
    fn for_each(&self, l0: f32, mut f: impl FnMut(Kind, f32, f32)) {
        let (dx, dy) = Self::spacing(l0);
        let l = self.wall_layers as i64;
        for j in -l..self.side_rows as i64 {
            let odd = j.rem_euclid(2) == 1;
            let n = self.columns as i64 - odd as i64;
            let shift = if odd { 0.5 } else { 0.0 };
            for i in -l..n + l {
                let fluid = j >= 0 && j < self.rows as i64 && i >= 0 && i < n;
                let wall = j < 0 || i < 0 || i >= n;
                let (x, y) = ((i as f32 + shift) * dx, j as f32 * dy);
                if fluid {
                    f(Kind::Fluid, x, y);
                } else if wall {
                    f(Kind::Wall, x, y);
                }
            }
        }
    }
}

/// Adds a [`TriangularPool`]: its fluid, then its walls, row by row from the
/// lowest wall row. Errors: [`Error::CapacityExceeded`] before anything is
/// added, [`Error::InvalidParameter`] for a pool without fluid or walls.
pub fn add_triangular_pool<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    p: &TriangularPool,
) -> Result<(), Error> {
    if p.columns < 2 || p.rows == 0 || p.wall_layers == 0 || p.side_rows < p.rows {
        return Err(Error::InvalidParameter {
            name: Param::TriangularPool,
            reason: "needs columns >= 2, rows >= 1, wall_layers >= 1 and side_rows >= rows",
        });
    }
    if s.len().saturating_add(p.particle_count()) > N {
        return Err(Error::CapacityExceeded {
            what: "particles",
            capacity: N,
        });
    }
    let l0 = s.config().l0;
    let mut result = Ok(());
    for pass in [Kind::Fluid, Kind::Wall] {
        p.for_each(l0, |k, x, y| {
            if k == pass && result.is_ok() {
                result = s.add_particle(k, x, y).map(|_| ());
            }
        });
    }
    result
}

/// The start lattice of a case's water and tank.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Packing {
    /// Particles at `(i l0, j l0)`. Under gravity this start rearranges once
    /// (see [`TriangularPool`]): the block drop then gains about 2 J/m
    /// of energy before the block touches the water.
    Square,
    /// The [`TriangularPool`] lattice, which is stable at rest. Sizes given
    /// in `l0` are turned into columns and rows of the same extent
    /// (rounded).
    Triangular,
}

/// The free drop of a rigid block (section 4.1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BlockCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Block particles along x.
    pub block_nx: u16,
    /// Block particles along y.
    pub block_ny: u16,
    /// Block density (kg/m^3).
    pub density: f32,
    /// Clear gap between the water surface and the block's bottom (m): the
    /// block's lowest row is at `top fluid row + l0 + gap`.
    pub gap: f32,
    /// Domain above the top of the tank walls (m); particles thrown higher
    /// leave the computation.
    pub headroom: f32,
    /// Start lattice of the water and the tank.
    pub packing: Packing,
}

impl BlockCase {
    /// The particles [`build_block`] adds.
    pub fn need(&self) -> Need {
        match self.pool() {
            None => Need::of(
                &self.tank,
                (self.fluid_nx, self.fluid_ny),
                (self.block_nx, self.block_ny),
            ),
            Some(p) => {
                let fluid = p.fluid_count() as u64;
                Need {
                    fluid,
                    tank: (p.particle_count() as u64).saturating_sub(fluid),
                    body: self.block_nx as u64 * self.block_ny as u64,
                }
            }
        }
    }

    /// The triangular pool of [`Packing::Triangular`] (`None` for the square
    /// lattice): the water's `fluid_nx l0` by `fluid_ny l0` and the walls'
    /// `side_height l0` in lattice columns and rows, rounded.
    pub fn pool(&self) -> Option<TriangularPool> {
        match self.packing {
            Packing::Square => None,
            Packing::Triangular => {
                let l0 = self.config.l0;
                let (dx, dy) = TriangularPool::spacing(l0);
                let n = |extent: u32, step: f32| {
                    let v = crate::math::roundf(extent as f32 * l0 / step);
                    if v.is_finite() && v >= 0.0 && v < u32::MAX as f32 {
                        v as u32
                    } else {
                        0
                    }
                };
                Some(TriangularPool {
                    columns: n(self.fluid_nx, dx),
                    rows: n(self.fluid_ny, dy),
                    wall_layers: self.tank.wall_layers,
                    side_rows: n(self.tank.side_height, dy),
                })
            }
        }
    }

    /// The still-water level (m): half a row above the top fluid row.
    pub fn still_water(&self) -> f32 {
        match self.pool() {
            None => (self.fluid_ny as f32 - 0.5) * self.config.l0,
            Some(p) => p.head(self.config.l0),
        }
    }

    /// The height of the tank's innermost floor layer (m).
    pub fn floor(&self) -> f32 {
        match self.pool() {
            None => -self.config.l0,
            Some(_) => -TriangularPool::spacing(self.config.l0).1,
        }
    }

    /// The paper's layout (see the module docs) on the triangular lattice,
    /// `l0` = 1 cm, a 10 cm gap.
    pub fn paper(density: f32) -> BlockCase {
        let config = Config {
            l0: 0.01,
            dt_max: 1.0e-3,
            solver: LinearSolverKind::PcgCoarse,
            ..Config::default()
        };
        BlockCase {
            config,
            tank: Tank {
                inner_width: 50,
                // 90 rows of the triangular lattice: 3308 particles in all.
                side_height: 84,
                wall_layers: 3,
                dummy_layers: 0,
            },
            fluid_nx: 50,
            fluid_ny: 50,
            block_nx: 10,
            block_ny: 10,
            density,
            gap: 0.10,
            headroom: 0.20,
            packing: Packing::Triangular,
        }
    }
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

fn tank_domain(l0: f32, t: &Tank, top: f32) -> Domain {
    let l = t.wall_layers as f32 + t.dummy_layers as f32;
    // Half a spacing (and two spacings at the sides) beyond the outermost
    // layer, so no lattice particle sits on the domain edge.
    Domain {
        xmin: -(l + 2.5) * l0,
        ymin: -(l + 0.5) * l0,
        xmax: (t.inner_width as f32 - 1.0 + l + 2.5) * l0,
        ymax: top,
    }
}

/// The checks the block and the plate layouts share: gap and headroom
/// finite and >= 0, the fluid no wider than the tank.
fn check_layout(gap: f32, headroom: f32, fluid_nx: u32, tank: &Tank) -> Result<(), Error> {
    if !(gap.is_finite() && gap >= 0.0) {
        return Err(Error::InvalidParameter {
            name: Param::Gap,
            reason: "must be >= 0",
        });
    }
    if !(headroom.is_finite() && headroom >= 0.0) {
        return Err(Error::InvalidParameter {
            name: Param::Headroom,
            reason: "must be >= 0",
        });
    }
    if fluid_nx > tank.inner_width {
        return Err(Error::InvalidParameter {
            name: Param::FluidNx,
            reason: "wider than the tank",
        });
    }
    Ok(())
}

/// Builds the block drop into `s` (which is reset). The block's bottom-centre
/// gauge is gauge 0.
pub fn build_block<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &BlockCase,
) -> Result<Built, Error> {
    if !(c.density.is_finite() && c.density > 0.0) {
        return Err(Error::InvalidParameter {
            name: Param::Density,
            reason: "must be > 0",
        });
    }
    check_layout(c.gap, c.headroom, c.fluid_nx, &c.tank)?;
    let l0 = c.config.l0;
    let hb = (c.block_ny as f32 - 1.0) * 0.5 * l0;
    let pool = c.pool();
    if let Some(p) = pool {
        if c.tank.dummy_layers != 0 || c.fluid_nx != c.tank.inner_width {
            return Err(Error::InvalidParameter {
                name: Param::TriangularPool,
                reason: "needs no dummy layers and fluid columns filling the tank",
            });
        }
        let (dx, dy) = TriangularPool::spacing(l0);
        let cy = (p.rows as f32 - 1.0) * dy + l0 + c.gap + hb;
        let cx = (p.columns as f32 - 1.0) * 0.5 * dx;
        let l = p.wall_layers as f32;
        let mut cfg = c.config;
        cfg.domain = Domain {
            xmin: -(l + 2.5) * dx,
            ymin: -(l + 0.5) * dy,
            xmax: (p.columns as f32 - 1.0 + l + 2.5) * dx,
            ymax: maxf_(p.side_rows as f32 * dy, cy + hb + l0) + c.headroom,
        };
        s.reset(cfg)?;
        add_triangular_pool(s, &p)?;
        return add_block(s, c, cx, cy, hb);
    }
    let top_fluid = (c.fluid_ny as f32 - 1.0) * l0;
    let cy = top_fluid + l0 + c.gap + hb;
    let cx = (c.tank.inner_width as f32 - 1.0) * 0.5 * l0;
    let top = maxf_(c.tank.side_height as f32 * l0, cy + hb + l0) + c.headroom;
    let mut cfg = c.config;
    cfg.domain = tank_domain(l0, &c.tank, top);
    s.reset(cfg)?;
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.fluid_nx, c.fluid_ny)?;
    add_tank(s, &c.tank)?;
    add_block(s, c, cx, cy, hb)
}

/// The block of [`build_block`] centred at `(cx, cy)`, half height `hb`,
/// with its bottom-centre gauge.
fn add_block<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &BlockCase,
    cx: f32,
    cy: f32,
    hb: f32,
) -> Result<Built, Error> {
    let body = s.add_body(BodySpec {
        cx,
        cy,
        nx: c.block_nx,
        ny: c.block_ny,
        angle: 0.0,
        motion: Motion::Free { density: c.density },
        shape: Shape::Rectangle,
    })?;
    s.add_gauge(body, 0.0, -hb)?;
    Ok(Built {
        counts: Counts::of(s),
        body,
        gauges: 1,
    })
}

/// The forced entry of a flat plate (section 4.2, Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PlateCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Plate particles along its length.
    pub plate_nx: u16,
    /// Plate particles across its thickness.
    pub plate_ny: u16,
    /// Incident angle (degrees), held constant. The plate is turned
    /// clockwise by it (its right end lower), which matches the sign of the
    /// paper's Table 2.
    pub angle_deg: f32,
    /// Entry speed `U` (m/s), downwards, held constant.
    pub velocity: f32,
    /// Clear gap between the water surface and the plate's lowest particle
    /// (m): that particle is at `top fluid row + l0 + gap`.
    pub gap: f32,
    /// Gauge positions along the plate's bottom, from its centre (m).
    pub gauges: [f32; 3],
    /// Sensing face of each gauge's transducer reading (m), see
    /// [`crate::gauge`]: 5 mm, the face of a miniature tank-test transducer.
    pub sensor_face: f32,
    /// Time constant of the transducer reading (s): 0.1 ms, a 1.6 kHz
    /// bandwidth, well inside what a 10-50 kHz tank-test acquisition records.
    pub sensor_tau: f32,
    /// Domain above the plate's top (m).
    pub headroom: f32,
}

impl PlateCase {
    /// The particles [`build_plate`] adds.
    pub fn need(&self) -> Need {
        Need::of(
            &self.tank,
            (self.fluid_nx, self.fluid_ny),
            (self.plate_nx, self.plate_ny),
        )
    }

    /// The paper's layout (see the module docs) at `angle_deg`: `l0` = 1 mm,
    /// U = 0.786 m/s, a 3 cm gap, gauges at the centre and +-L (L = 2 cm).
    pub fn paper(angle_deg: f32) -> PlateCase {
        let config = Config {
            l0: 0.001,
            dt_max: 5.0e-4,
            solver: LinearSolverKind::PcgCoarse,
            ..Config::default()
        };
        PlateCase {
            config,
            tank: Tank {
                inner_width: 100,
                side_height: 100,
                wall_layers: 4,
                dummy_layers: 0,
            },
            fluid_nx: 100,
            fluid_ny: 100,
            plate_nx: 60,
            plate_ny: 5,
            angle_deg,
            velocity: 0.786,
            gap: 0.03,
            gauges: [-0.02, 0.0, 0.02],
            sensor_face: 0.005,
            sensor_tau: 1.0e-4,
            headroom: 0.01,
        }
    }
}

fn maxf_(a: f32, b: f32) -> f32 {
    crate::math::maxf(a, b)
}

/// Builds the plate entry into `s` (which is reset). Gauges 0, 1, 2 are at
/// `gauges[0..3]` along the plate's bottom.
pub fn build_plate<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &PlateCase,
) -> Result<Built, Error> {
    if !(c.angle_deg.is_finite() && c.angle_deg >= 0.0 && c.angle_deg <= 45.0) {
        return Err(Error::InvalidParameter {
            name: Param::AngleDeg,
            reason: "must be in [0, 45] degrees",
        });
    }
    if !(c.velocity.is_finite() && c.velocity > 0.0) {
        return Err(Error::InvalidParameter {
            name: Param::Velocity,
            reason: "must be > 0",
        });
    }
    check_layout(c.gap, c.headroom, c.fluid_nx, &c.tank)?;
    let l0 = c.config.l0;
    let a = c.angle_deg * (core::f32::consts::PI / 180.0);
    let (sa, ca) = (crate::math::sinf(a), crate::math::cosf(a));
    let hx = (c.plate_nx as f32 - 1.0) * 0.5 * l0;
    let hy = (c.plate_ny as f32 - 1.0) * 0.5 * l0;
    let top_fluid = (c.fluid_ny as f32 - 1.0) * l0;
    // The plate is turned clockwise by alpha, so its right end is the lower
    // one: the wetting front then runs leftwards and the water under the
    // bottom centre moves to -x, the sign of the paper's Table 2 (u < 0).
    // Lowest particle: the corner (+hx, -hy).
    let low = top_fluid + l0 + c.gap;
    let cy = low + hx * sa + hy * ca;
    let cx = (c.tank.inner_width as f32 - 1.0) * 0.5 * l0;
    let high = cy + hx * sa + hy * ca;
    let top = maxf_(c.tank.side_height as f32 * l0, high + l0) + c.headroom;
    let mut cfg = c.config;
    cfg.domain = tank_domain(l0, &c.tank, top);
    s.reset(cfg)?;
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.fluid_nx, c.fluid_ny)?;
    add_tank(s, &c.tank)?;
    let body = s.add_body(BodySpec {
        cx,
        cy,
        nx: c.plate_nx,
        ny: c.plate_ny,
        angle: -a,
        motion: Motion::Forced {
            vx: 0.0,
            vy: -c.velocity,
        },
        shape: Shape::Rectangle,
    })?;
    for g in c.gauges {
        s.add_transducer(body, g, -hy, c.sensor_face, c.sensor_tau)?;
    }
    Ok(Built {
        counts: Counts::of(s),
        body,
        gauges: c.gauges.len(),
    })
}

/// The forced entry of a symmetric 2-D wedge into calm water at constant
/// speed: the benchmark of the similarity solution (Wagner 1932; Dobrovol'skaya
/// 1969; Zhao & Faltinsen 1993), whose pressure on the faces scales with
/// `rho V^2` and whose wetted half-width grows as `V t`.
///
/// The wedge is a [`Shape::Wedge`] body, keel down, its keel apex on the
/// tank's centre line, moving at `(0, -velocity)` (like the plate of
/// [`build_plate`], eqs. (13)-(18) with the motion prescribed).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct WedgeCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Deadrise angle `beta` between each face and the horizontal
    /// (degrees), in `(0, 90)`.
    pub deadrise_deg: f32,
    /// Particles along each face per layer (the body's `nx`).
    pub face_particles: u16,
    /// Layers across the wall (the body's `ny`).
    pub layers: u16,
    /// Entry speed `V` (m/s), downwards, held constant.
    pub velocity: f32,
    /// Clear gap between the water surface (half a spacing above the top
    /// fluid row) and the keel apex on the wedge's outer surface (m).
    pub gap: f32,
    /// Domain above the wedge's top (m).
    pub headroom: f32,
}

impl WedgeCase {
    /// The particles [`build_wedge`] adds (`2 face_particles layers` for the
    /// body: two faces).
    pub fn need(&self) -> Need {
        let body = 2 * (self.face_particles as u64 * self.layers as u64);
        Need::with_body(&self.tank, (self.fluid_nx, self.fluid_ny), body)
    }

    /// The benchmark's default at `deadrise_deg`: `l0` = 1 mm, no gravity
    /// and no viscosity (the similarity solution has neither), V = 1 m/s, a
    /// 1 mm gap; 240 x 120 fluid in a tank 240 `l0` wide with sides 160 `l0`
    /// high and 4 wall layers; a wedge of 5 layers whose chine is about 50
    /// `l0` from the centre line (`face_particles = round(50 / cos beta)`),
    /// so about 50 `l0` of water on either side stays undisturbed by the
    /// walls at the early times the similarity solution describes. At 30
    /// deg that is 31 652 particles; the total stays under 48 000 (the
    /// harness's largest capacity) up to about 88 deg. A `deadrise_deg`
    /// outside `(0, 90)` gives a case that [`build_wedge`] rejects.
    pub fn standard(deadrise_deg: f32) -> WedgeCase {
        let config = Config {
            l0: 0.001,
            dt_max: 5.0e-4,
            gx: 0.0,
            gy: 0.0,
            nu: 0.0,
            solver: LinearSolverKind::PcgCoarse,
            ..Config::default()
        };
        let cos = crate::math::cosf(deadrise_deg * DEG);
        // Rounded to the nearest (saturating; NaN and negatives give 0).
        let face = 50.0 / cos + 0.5;
        let face_particles = if (1.0..65_536.0).contains(&face) {
            face as u16
        } else {
            0
        };
        WedgeCase {
            config,
            tank: Tank {
                inner_width: 240,
                side_height: 160,
                wall_layers: 4,
                dummy_layers: 0,
            },
            fluid_nx: 240,
            fluid_ny: 120,
            deadrise_deg,
            face_particles,
            layers: 5,
            velocity: 1.0,
            gap: 0.001,
            headroom: 0.01,
        }
    }

    /// The deadrise angle (rad).
    pub fn deadrise(&self) -> f32 {
        self.deadrise_deg * DEG
    }

    /// The keel apex at the start (m): on the tank's centre line, `gap`
    /// above the water surface (each fluid particle stands for an `l0`
    /// cell, so the surface is half a spacing above the top row).
    pub fn keel(&self) -> (f32, f32) {
        let l0 = self.config.l0;
        let x = (self.tank.inner_width as f32 - 1.0) * 0.5 * l0;
        let top_fluid = (self.fluid_ny as f32 - 1.0) * l0;
        (x, top_fluid + 0.5 * l0 + self.gap)
    }

    /// Half-width of the wedge's outer surface at the chine (m): the outer
    /// corner of the last cell of an outer row, `(nx l0 + l0/2 tan b) cos b
    /// = nx l0 cos b + l0/2 sin b` from the centre line (see [`Shape::Wedge`]).
    pub fn half_width(&self) -> f32 {
        let l0 = self.config.l0;
        let b = self.deadrise();
        let (sin, cos) = (crate::math::sinf(b), crate::math::cosf(b));
        self.face_particles as f32 * l0 * cos + 0.5 * l0 * sin
    }

    /// Body-local index ranges of the outer surface rows (layer 0, in
    /// contact with the water), right face then left, each from the keel
    /// to the chine: element `i` of one is the mirror image of element `i`
    /// of the other (see [`Shape::Wedge`]). Add the body's first particle
    /// index ([`crate::rigid::Body::start`]) for solver indices.
    pub fn surface_rows(&self) -> (Range<usize>, Range<usize>) {
        let nx = self.face_particles as usize;
        // Saturating: 65535^2 + 65535 still fits a 32-bit usize, but only just.
        let face = nx.saturating_mul(self.layers as usize);
        (0..nx, face..face.saturating_add(nx))
    }

    /// Largest `|x|` of a wedge particle's cell from the centre line (m):
    /// the outermost centres, `(nx - 1/2) l0 cos b` in every layer, plus
    /// half a spacing.
    fn extent(&self) -> f32 {
        let l0 = self.config.l0;
        let cos = crate::math::cosf(self.deadrise());
        (self.face_particles as f32 - 0.5) * l0 * cos + 0.5 * l0
    }

    /// Height of the highest wedge particle above the keel (m): the last
    /// particle of the innermost layer, `(nx - 1/2) l0 sin b + (ny - 1/2)
    /// l0 / cos b`.
    fn height(&self) -> f32 {
        let l0 = self.config.l0;
        let b = self.deadrise();
        let (sin, cos) = (crate::math::sinf(b), crate::math::cosf(b));
        (self.face_particles as f32 - 0.5) * l0 * sin + (self.layers as f32 - 0.5) * l0 / cos
    }
}

/// Degrees to radians.
const DEG: f32 = core::f32::consts::PI / 180.0;

/// Builds the wedge entry into `s` (which is reset): the fluid, the tank,
/// then the wedge (see [`WedgeCase`]). No gauges: the outer rows'
/// pressures are read from the particles ([`WedgeCase::surface_rows`]).
pub fn build_wedge<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &WedgeCase,
) -> Result<Built, Error> {
    if !(c.deadrise_deg.is_finite() && c.deadrise_deg > 0.0 && c.deadrise_deg < 90.0) {
        return Err(Error::InvalidParameter {
            name: Param::Deadrise,
            reason: "must be in (0, 90) degrees",
        });
    }
    if !(c.velocity.is_finite() && c.velocity > 0.0) {
        return Err(Error::InvalidParameter {
            name: Param::Velocity,
            reason: "must be > 0",
        });
    }
    check_layout(c.gap, c.headroom, c.fluid_nx, &c.tank)?;
    let l0 = c.config.l0;
    // The tank's inner wall faces are half a spacing inside its innermost
    // wall particles, `inner_width l0 / 2` from the centre line.
    if !(c.extent() < c.tank.inner_width as f32 * 0.5 * l0) {
        return Err(Error::InvalidParameter {
            name: Param::WedgeWidth,
            reason: "the wedge is wider than the tank",
        });
    }
    let (cx, cy) = c.keel();
    let top = maxf_(c.tank.side_height as f32 * l0, cy + c.height() + l0) + c.headroom;
    let mut cfg = c.config;
    cfg.domain = tank_domain(l0, &c.tank, top);
    s.reset(cfg)?;
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.fluid_nx, c.fluid_ny)?;
    add_tank(s, &c.tank)?;
    let body = s.add_body(BodySpec {
        cx,
        cy,
        nx: c.face_particles,
        ny: c.layers,
        angle: 0.0,
        motion: Motion::Forced {
            vx: 0.0,
            vy: -c.velocity,
        },
        shape: Shape::Wedge {
            deadrise: c.deadrise(),
        },
    })?;
    Ok(Built {
        counts: Counts::of(s),
        body,
        gauges: 0,
    })
}

/// The dam break of Koshizuka & Oka (1996) / Martin & Moyce (1952): a water
/// column of width `a` and height `2a` (n^2 = 2) against the left wall of a
/// tank `4a` long, released at t = 0. The surge front `z(t)` along the floor
/// is compared as `Z = z/a` against `T = t sqrt(2g/a)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DamBreakCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// Column width in `l0` (`a = width l0`); the height is twice it.
    pub width: u32,
    /// Tank length in column widths (4 in Koshizuka & Oka).
    pub tank_widths: u32,
    /// Wall layers.
    pub wall_layers: u32,
    /// Dummy layers.
    pub dummy_layers: u32,
}

impl DamBreakCase {
    /// The particles [`build_dam_break`] adds (a `width` x `2 width` column).
    pub fn need(&self) -> Need {
        Need::of(
            &self.tank(),
            (self.width, self.width.saturating_mul(2)),
            (0, 0),
        )
    }

    /// `a` = 0.1 m at `l0` = 5 mm (20 x 40 particles), tank 0.4 m long.
    pub fn standard() -> DamBreakCase {
        DamBreakCase {
            config: Config {
                l0: 0.005,
                dt_max: 1.0e-3,
                solver: LinearSolverKind::PcgCoarse,
                ..Config::default()
            },
            width: 20,
            tank_widths: 4,
            wall_layers: 3,
            dummy_layers: 0,
        }
    }

    /// Column width `a` (m).
    pub fn a(&self) -> f32 {
        self.width as f32 * self.config.l0
    }

    /// The tank: `tank_widths` columns long, side walls 2.5 `a` high (the
    /// column's 2 `a` and headroom for the run-up).
    pub fn tank(&self) -> Tank {
        Tank {
            inner_width: self.width.saturating_mul(self.tank_widths),
            side_height: self.width.saturating_mul(2).saturating_add(self.width / 2),
            wall_layers: self.wall_layers,
            dummy_layers: self.dummy_layers,
        }
    }
}

/// Builds the dam break into `s` (which is reset).
pub fn build_dam_break<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &DamBreakCase,
) -> Result<Counts, Error> {
    if c.width == 0 {
        return Err(Error::InvalidParameter {
            name: Param::Width,
            reason: "must be >= 1",
        });
    }
    if c.tank_widths < 2 {
        return Err(Error::InvalidParameter {
            name: Param::TankWidths,
            reason: "must be >= 2",
        });
    }
    let l0 = c.config.l0;
    let tank = c.tank();
    let mut cfg = c.config;
    cfg.domain = tank_domain(l0, &tank, (tank.side_height as f32 + c.width as f32) * l0);
    s.reset(cfg)?;
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.width, 2 * c.width)?;
    add_tank(s, &tank)?;
    Ok(Counts::of(s))
}

/// Still water in a tank: the canonical MPS check, runnable from the harness.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HydrostaticCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// Water columns (and tank inner width) in `l0`.
    pub width: u32,
    /// Water rows.
    pub depth: u32,
    /// Wall layers.
    pub wall_layers: u32,
    /// Dummy layers.
    pub dummy_layers: u32,
}

impl HydrostaticCase {
    /// The particles [`build_hydrostatic`] adds.
    pub fn need(&self) -> Need {
        Need::of(&self.tank(), (self.width, self.depth), (0, 0))
    }

    /// 20 x 20 water at `l0` = 1 cm with the default scheme at the paper's
    /// radii, no viscosity, in a tank of 3 wall layers.
    pub fn standard() -> HydrostaticCase {
        HydrostaticCase {
            config: Config {
                l0: 0.01,
                dt_max: 1.0e-3,
                solver: LinearSolverKind::PcgCoarse,
                ..Config::default()
            },
            width: 20,
            depth: 20,
            wall_layers: 3,
            dummy_layers: 0,
        }
    }

    /// Pressure head of a fluid row `j` (m). Each particle stands for an
    /// `l0 x l0` cell, so the water of `depth` rows is `depth l0` deep and
    /// its surface is half a spacing above the top row: the head at row `j`
    /// is `(depth - 1/2 - j) l0`. (The top row, held at `P = 0` by the
    /// Dirichlet condition, puts the discrete surface between `depth - 1`
    /// and `depth`; the difference is first order in `l0`.)
    pub fn head(&self, j: u32) -> f32 {
        (self.depth as f32 - 0.5 - j as f32) * self.config.l0
    }

    /// The tank: as wide as the water, side walls 1.5 times its depth.
    pub fn tank(&self) -> Tank {
        Tank {
            inner_width: self.width,
            side_height: self.depth.saturating_add(self.depth / 2),
            wall_layers: self.wall_layers,
            dummy_layers: self.dummy_layers,
        }
    }
}

/// Builds the still-water tank into `s` (which is reset).
pub fn build_hydrostatic<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &HydrostaticCase,
) -> Result<Counts, Error> {
    if c.width == 0 || c.depth == 0 {
        return Err(Error::InvalidParameter {
            name: Param::Width,
            reason: "width and depth must be >= 1",
        });
    }
    let l0 = c.config.l0;
    let tank = c.tank();
    let mut cfg = c.config;
    cfg.domain = tank_domain(l0, &tank, (tank.side_height as f32 + 4.0) * l0);
    s.reset(cfg)?;
    s.add_rect(Kind::Fluid, 0.0, 0.0, c.width, c.depth)?;
    add_tank(s, &tank)?;
    Ok(Counts::of(s))
}
