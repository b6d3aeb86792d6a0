//! The world object: particles, grid, PPE storage, bodies and gauges, and the
//! semi-implicit step of the paper's fig. 4.
//!
//! # The step
//! 1. Time step (20): `dt = min(dt_max, C l0 / u_max)`.
//! 2. Explicit part: `u* = u^n + dt (nu <lap u> + g)`, `r* = r^n + dt u*` (8).
//!    Forced bodies take their prescribed velocity.
//! 3. Optional collision model (pairs closer than `distance l0`).
//! 4. Number density `n*` (5) at `r*`; free-surface particles `n* < beta n0`
//!    (19) get the Dirichlet condition `P = 0`.
//! 5. PPE (9) assembled and solved (see `mps_core::ppe`); negative pressures
//!    clamped to 0 when configured.
//! 6. Correction (10) `u' = -(dt/rho_i) <grad P>_i`, then (11) and (12), for
//!    fluid and free-body particles.
//! 7. Bodies made rigid again, (13)-(18); forced bodies placed on their path.
//! 8. Gauges read; non-finite values reported.
//!
//! # Other densities than water's
//! Eq. (9) is used divided by the density, `<div (1/rho) grad P> =
//! -(gamma/dt^2)(n* - n0)/n0`, with the pair density `(rho_i + rho_j)/2` in
//! the Laplacian, and the particle's own density in the correction (10).
//! For water alone this is exactly (9). A free body uses its own density;
//! walls and forced bodies use the water's.

use crate::coarse;
use crate::config::{Config, GradientForm, SurfaceTest};
use crate::digest::{FieldDigests, Fnv64};
use crate::energy::{self, Energy};
use crate::error::{Error, Field, Param};
use crate::gauge::{Gauge, GAUGE_PARTICLES, GAUGE_RADIUS};
use crate::grid::{Grid, NO_CELL};
use crate::kernel::Lattice;
use crate::math::{maxf, sqrtf};
use crate::operators;
use crate::particles::{Kind, Particles, ACTIVE, CLAMPED, ENCLOSED, SURFACE, UNKNOWN};
use crate::ppe::{self, Csr, Work};
use crate::rigid::{Body, BodySpec, Motion, Shape};
use crate::scalar::Scalar;
use crate::{MAX_BODIES, MAX_GAUGES};

/// Phases of a step, reported to the observer of [`Solver::step_observed`]
/// as each one ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Phase {
    /// Time step, viscosity, gravity, forced motion.
    Explicit,
    /// Binning into the grid (and the collision model).
    Neighbours,
    /// Number density and surface detection.
    Density,
    /// PPE assembly.
    Assembly,
    /// PPE solve.
    Solve,
    /// Correction, rigid bodies, gauges, checks.
    Rest,
}

impl Phase {
    /// The phases in the order of a step.
    pub const ALL: [Phase; 6] = [
        Phase::Explicit,
        Phase::Neighbours,
        Phase::Density,
        Phase::Assembly,
        Phase::Solve,
        Phase::Rest,
    ];

    /// This phase's place in [`Phase::ALL`] (for per-phase tables).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StepReport {
    /// Steps completed (this one included).
    pub step: u32,
    /// Time after the step (s).
    pub time: f32,
    /// The step's `dt` (s).
    pub dt: f32,
    /// Largest particle speed before the step (m/s).
    pub u_max: f32,
    /// PPE iterations.
    pub iterations: u32,
    /// PPE true relative residual.
    pub residual: f32,
    /// Whether the PPE solve reached the tolerance.
    pub converged: bool,
    /// PPE unknowns.
    pub unknowns: u32,
    /// Off-diagonal matrix entries used (the matrix takes two more slots
    /// per row, see `mps_core::ppe::Csr`).
    pub entries: u32,
    /// Free-surface particles.
    pub surface: u32,
    /// Of these, the ones whose neighbours surround them in all eight
    /// directions (`operators::surrounded`): flagged by the surface test
    /// although not at a free surface, so Dirichlet holes `P = 0` in the bulk.
    pub surface_enclosed: u32,
    /// Negative pressures set to 0 by the clamp
    /// ([`Config::clamp_negative`](crate::Config)).
    pub clamped: u32,
    /// Fluid particles dropped so far for leaving the domain.
    pub out_of_domain: u32,
    /// Whether the projection operator's coefficients fitted in the spare
    /// matrix slots (evaluated once for the solve, not at every product;
    /// the same operator either way, but without them the coarse level of
    /// `pcg_coarse` is built by probing, which rounds differently).
    pub coefficients_cached: bool,
    /// Products with the PPE operator in this step's solve (the iterations,
    /// the true residuals of the restarts and the coarse level's probes):
    /// what the bench divides the solve's time by.
    pub products: u32,
}

/// The MPS solver for up to `N` particles and `M` PPE matrix slots.
///
/// It is large (hundreds of bytes per particle): keep it in a `static`, on a
/// thread with a big stack, or in a `Box` built on such a thread.
pub struct Solver<const N: usize, const M: usize> {
    cfg: Config,
    configured: bool,
    parts: Particles<N>,
    grid: Grid<N>,
    a: Csr<N, M>,
    b: [f32; N],
    work: Work<N>,
    bodies: heapless::Vec<Body, MAX_BODIES>,
    gauges: heapless::Vec<Gauge, MAX_GAUGES>,
    small: Lattice,
    lap: Lattice,
    time: f32,
    steps: u32,
    out_count: u32,
    last: StepReport,
    work_done: energy::Work,
    /// Each body's wetting, tracked when `contact_courant > 0`.
    wetting: [crate::contact::Wetting; MAX_BODIES],
}

const EMPTY_LATTICE: Lattice = Lattice {
    re: 0.0,
    n0: 0.0,
    lambda: 0.0,
    strain: 0.0,
};

impl<const N: usize, const M: usize> Default for Solver<N, M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Checked when a capacity is instantiated (`Solver::<N, M>::new`): the
    /// grid and the matrix columns index particles with `u16`.
    const FITS_U16: () = assert!(
        N <= crate::grid::MAX_PARTICLES,
        "Solver<N, M>: N must be at most 65 535 (u16 particle indices)"
    );

    /// An empty, unconfigured solver: `const` and all zero bits, so that a
    /// `static` of it lands in `.bss` and takes no flash for an initial image.
    /// The configuration here is a placeholder (every enum at its first
    /// variant, every flag off); [`Solver::reset`] must install a real one
    /// before any use; until then the fallible calls return
    /// [`Error::NotConfigured`].
    pub const fn new() -> Self {
        // A capacity the u16 indices cannot address fails to compile.
        #[allow(clippy::let_unit_value)]
        let () = Self::FITS_U16;
        Solver {
            cfg: Config {
                l0: 0.0,
                re_small: 0.0,
                re_lap: 0.0,
                beta: 0.0,
                courant: 0.0,
                dt_max: 0.0,
                rho: 0.0,
                gx: 0.0,
                gy: 0.0,
                nu: 0.0,
                gradient: GradientForm::Printed,
                clamp_negative: false,
                solver: crate::config::LinearSolverKind::Jacobi,
                tolerance: 0.0,
                max_iterations: 0,
                require_convergence: false,
                source: crate::config::Source::Density,
                relaxation: 0.0,
                compressibility: 0.0,
                collision: None,
                surface: SurfaceTest::NumberDensity,
                operator: crate::config::PpeOperator::Laplacian,
                wall_surface: false,
                body_courant: 0.0,
                contact_courant: 0.0,
                density_time: 0.0,
                shifting: None,
                domain: crate::config::Domain {
                    xmin: 0.0,
                    ymin: 0.0,
                    xmax: 0.0,
                    ymax: 0.0,
                },
            },
            configured: false,
            parts: Particles::new(),
            grid: Grid::new(),
            a: Csr::new(),
            b: [0.0; N],
            work: Work::new(),
            bodies: heapless::Vec::new(),
            gauges: heapless::Vec::new(),
            small: EMPTY_LATTICE,
            lap: EMPTY_LATTICE,
            time: 0.0,
            steps: 0,
            out_count: 0,
            last: StepReport {
                step: 0,
                time: 0.0,
                dt: 0.0,
                u_max: 0.0,
                iterations: 0,
                residual: 0.0,
                // No solve yet; `reset` sets it (nothing unconverged so far).
                converged: false,
                unknowns: 0,
                entries: 0,
                surface: 0,
                surface_enclosed: 0,
                clamped: 0,
                out_of_domain: 0,
                coefficients_cached: false,
                products: 0,
            },
            work_done: energy::Work::ZERO,
            wetting: [crate::contact::Wetting::DRY; MAX_BODIES],
        }
    }

    /// Validates `cfg`, removes all particles, bodies and gauges, and sets
    /// the lattice constants and the grid.
    pub fn reset(&mut self, cfg: Config) -> Result<(), Error> {
        self.configured = false;
        cfg.validate()?;
        let small = Lattice::new(cfg.re_small).ok_or(Error::InvalidParameter {
            name: Param::ReSmall,
            reason: "must be in (1, 64] l0",
        })?;
        let lap = Lattice::new(cfg.re_lap).ok_or(Error::InvalidParameter {
            name: Param::ReLap,
            reason: "must be in (1, 64] l0",
        })?;
        // Cells cover the small radius in one cell and the Laplacian radius in
        // two; a hair above, so that rounding in the cell coordinates can
        // never separate two neighbours by one cell more.
        let mut rmax = maxf(cfg.re_small, 0.5 * cfg.re_lap);
        if let Some(c) = cfg.collision {
            rmax = maxf(rmax, c.distance);
        }
        let h = rmax * cfg.l0 * 1.001;
        let d = cfg.domain;
        self.grid.configure(d.xmin, d.ymin, d.xmax, d.ymax, h)?;
        self.cfg = cfg;
        self.small = small;
        self.lap = lap;
        self.parts.len = 0;
        self.bodies.clear();
        self.gauges.clear();
        self.time = 0.0;
        self.steps = 0;
        self.out_count = 0;
        self.work_done = energy::Work::ZERO;
        self.wetting = [crate::contact::Wetting::DRY; MAX_BODIES];
        self.last = StepReport {
            converged: true,
            ..StepReport::default()
        };
        self.configured = true;
        Ok(())
    }

    fn check_configured(&self) -> Result<(), Error> {
        if self.configured {
            Ok(())
        } else {
            Err(Error::NotConfigured)
        }
    }

    // ----------------------------------------------------------------- builders

    /// Adds one particle at rest. Returns its index.
    pub fn add_particle(&mut self, kind: Kind, x: f32, y: f32) -> Result<usize, Error> {
        self.check_configured()?;
        let i = self.parts.len;
        if i >= N {
            return Err(Error::CapacityExceeded {
                what: "particles",
                capacity: N,
            });
        }
        if kind == Kind::Rigid {
            return Err(Error::InvalidParameter {
                name: Param::Kind,
                reason: "rigid particles are added with add_body",
            });
        }
        if self.grid.coords(x, y).is_none() {
            return Err(Error::OutOfDomain { particle: i });
        }
        self.push_raw(kind, 0, x, y);
        Ok(i)
    }

    fn push_raw(&mut self, kind: Kind, body: u8, x: f32, y: f32) {
        let p = &mut self.parts;
        let i = p.len;
        p.x[i] = x;
        p.y[i] = y;
        p.u[i] = 0.0;
        p.v[i] = 0.0;
        p.p[i] = 0.0;
        p.n[i] = 0.0;
        p.kind[i] = kind;
        p.body[i] = body;
        p.flags[i] = ACTIVE;
        p.len += 1;
    }

    /// Adds an `nx x ny` block of particles of `kind` at spacing `l0`, the
    /// first at `(x0, y0)`, row by row. Returns the index range's start.
    pub fn add_rect(
        &mut self,
        kind: Kind,
        x0: f32,
        y0: f32,
        nx: u32,
        ny: u32,
    ) -> Result<usize, Error> {
        self.check_configured()?;
        let start = self.parts.len;
        // In u64: `nx ny` overflows a 32-bit usize.
        let total = nx as u64 * ny as u64;
        if total == 0 {
            return Ok(start);
        }
        if start as u64 + total > N as u64 {
            return Err(Error::CapacityExceeded {
                what: "particles",
                capacity: N,
            });
        }
        let l0 = self.cfg.l0;
        for j in 0..ny {
            for i in 0..nx {
                self.add_particle(kind, x0 + i as f32 * l0, y0 + j as f32 * l0)?;
            }
        }
        Ok(start)
    }

    /// Adds a rigid body (a rectangle or a wedge, see [`Shape`]); returns
    /// its index.
    pub fn add_body(&mut self, spec: BodySpec) -> Result<usize, Error> {
        self.check_configured()?;
        if self.bodies.len() >= MAX_BODIES {
            return Err(Error::CapacityExceeded {
                what: "bodies",
                capacity: MAX_BODIES,
            });
        }
        if spec.nx == 0 || spec.ny == 0 {
            return Err(Error::InvalidParameter {
                name: Param::BodySize,
                reason: "nx and ny must be >= 1",
            });
        }
        if !(spec.cx.is_finite() && spec.cy.is_finite() && spec.angle.is_finite()) {
            return Err(Error::InvalidParameter {
                name: Param::BodyPosition,
                reason: "must be finite",
            });
        }
        if let Shape::Wedge { deadrise } = spec.shape {
            if !(deadrise.is_finite() && deadrise > 0.0 && deadrise < core::f32::consts::FRAC_PI_2)
            {
                return Err(Error::InvalidParameter {
                    name: Param::Deadrise,
                    reason: "must be in (0, pi/2) rad",
                });
            }
        }
        match spec.motion {
            Motion::Free { density } => {
                if !(density.is_finite() && density > 0.0) {
                    return Err(Error::InvalidParameter {
                        name: Param::BodyDensity,
                        reason: "must be > 0",
                    });
                }
            }
            Motion::Forced { vx, vy } => {
                if !(vx.is_finite() && vy.is_finite()) {
                    return Err(Error::InvalidParameter {
                        name: Param::BodyVelocity,
                        reason: "must be finite",
                    });
                }
            }
        }
        let start = self.parts.len;
        // In u64: a wedge's `2 nx ny` overflows a 32-bit usize.
        if start as u64 + spec.particle_count() > N as u64 {
            return Err(Error::CapacityExceeded {
                what: "particles",
                capacity: N,
            });
        }
        let count = spec.particle_count() as usize;
        let (vx, vy) = match spec.motion {
            Motion::Free { .. } => (0.0, 0.0),
            Motion::Forced { vx, vy } => (vx, vy),
        };
        let body = Body {
            spec,
            start,
            count,
            cx: spec.cx,
            cy: spec.cy,
            angle: spec.angle,
            vx,
            vy,
            omega: 0.0,
            fx: 0.0,
            fy: 0.0,
        };
        let index = self.bodies.len();
        for _ in 0..count {
            self.push_raw(Kind::Rigid, index as u8, 0.0, 0.0);
        }
        let p = &mut self.parts;
        body.place(self.cfg.l0, &mut p.x, &mut p.y, &mut p.u, &mut p.v);
        for i in start..start + count {
            if self.grid.coords(p.x[i], p.y[i]).is_none() {
                p.len = start;
                return Err(Error::OutOfDomain { particle: i });
            }
        }
        // Cannot fail: checked above.
        let _ = self.bodies.push(body);
        Ok(index)
    }

    /// Adds a point gauge on `body` at the body-frame point `(local_x,
    /// local_y)` (m): its transducer reading is the point reading.
    pub fn add_gauge(&mut self, body: usize, local_x: f32, local_y: f32) -> Result<usize, Error> {
        self.add_transducer(body, local_x, local_y, 0.0, 0.0)
    }

    /// Adds a gauge whose transducer reading averages the pressure over a
    /// face of length `face` (m) along the body's x axis, centred on the
    /// point, and low-passes it with time constant `tau` (s); see
    /// [`crate::gauge`].
    ///
    /// The face is the rectangle's: particles whose body-frame `y` is within
    /// `l0/2` of the point's, along the body's x axis. On a wedge the same
    /// rule applies (it does not follow the inclined faces), so there a
    /// point gauge (`face = 0`) is the meaningful reading.
    pub fn add_transducer(
        &mut self,
        body: usize,
        local_x: f32,
        local_y: f32,
        face: f32,
        tau: f32,
    ) -> Result<usize, Error> {
        self.check_configured()?;
        let b = *self.bodies.get(body).ok_or(Error::UnknownBody { body })?;
        if self.gauges.len() >= MAX_GAUGES {
            return Err(Error::CapacityExceeded {
                what: "gauges",
                capacity: MAX_GAUGES,
            });
        }
        if !(local_x.is_finite() && local_y.is_finite()) {
            return Err(Error::InvalidParameter {
                name: Param::GaugePosition,
                reason: "must be finite",
            });
        }
        if !(face.is_finite() && face >= 0.0) {
            return Err(Error::InvalidParameter {
                name: Param::GaugeFace,
                reason: "must be finite and >= 0",
            });
        }
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(Error::InvalidParameter {
                name: Param::GaugeTimeConstant,
                reason: "must be finite and >= 0",
            });
        }
        let l0 = self.cfg.l0;
        let r2max = (GAUGE_RADIUS * l0) * (GAUGE_RADIUS * l0);
        let mut particles = [0u32; GAUGE_PARTICLES];
        let mut count = 0u8;
        for k in 0..b.count {
            let (qx, qy) = b.local(k, l0);
            let dx = qx - local_x;
            let dy = qy - local_y;
            if dx * dx + dy * dy <= r2max && (count as usize) < GAUGE_PARTICLES {
                particles[count as usize] = (b.start + k) as u32;
                count += 1;
            }
        }
        if count == 0 {
            return Err(Error::InvalidParameter {
                name: Param::GaugePosition,
                reason: "no body particle within 0.75 l0 of it",
            });
        }
        // The face: particles of the point's row (within l0/2 of local_y)
        // whose strip [qx - l0/2, qx + l0/2] overlaps [x - face/2, x + face/2].
        let (mut face_particles, mut face_weights) =
            ([0u32; GAUGE_PARTICLES], [0.0f32; GAUGE_PARTICLES]);
        let mut face_count = 0u8;
        if face > 0.0 {
            let (lo, hi) = (local_x - 0.5 * face, local_x + 0.5 * face);
            let mut total = 0.0f32;
            for k in 0..b.count {
                let (qx, qy) = b.local(k, l0);
                if !((qy - local_y).abs() <= 0.5 * l0) {
                    continue;
                }
                let overlap = crate::math::minf(qx + 0.5 * l0, hi) - maxf(qx - 0.5 * l0, lo);
                if overlap > 0.0 {
                    if face_count as usize >= GAUGE_PARTICLES {
                        return Err(Error::CapacityExceeded {
                            what: "gauge face particles",
                            capacity: GAUGE_PARTICLES,
                        });
                    }
                    face_particles[face_count as usize] = (b.start + k) as u32;
                    face_weights[face_count as usize] = overlap;
                    total += overlap;
                    face_count += 1;
                }
            }
            if face_count == 0 {
                return Err(Error::InvalidParameter {
                    name: Param::GaugeFace,
                    reason: "covers no body particle of the gauge's row",
                });
            }
            for w in face_weights[..face_count as usize].iter_mut() {
                *w /= total;
            }
        } else {
            let w = 1.0 / count as f32;
            for k in 0..count as usize {
                face_particles[k] = particles[k];
                face_weights[k] = w;
            }
            face_count = count;
        }
        let g = Gauge {
            body,
            local_x,
            local_y,
            particles,
            count,
            face,
            tau,
            face_particles,
            face_weights,
            face_count,
            value: 0.0,
            max: 0.0,
            t_max: 0.0,
            step_max: 0,
            reading: 0.0,
            reading_max: 0.0,
            reading_t_max: 0.0,
            face_value: 0.0,
        };
        let index = self.gauges.len();
        let _ = self.gauges.push(g);
        Ok(index)
    }

    // ---------------------------------------------------------------- accessors

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }
    /// Particles in use.
    pub fn len(&self) -> usize {
        self.parts.len
    }
    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.parts.len == 0
    }
    /// Particle capacity `N`.
    pub const fn capacity(&self) -> usize {
        N
    }
    /// Matrix-entry capacity `M`.
    pub const fn entry_capacity(&self) -> usize {
        M
    }
    /// Read access to the particle arrays.
    pub fn particles(&self) -> &Particles<N> {
        &self.parts
    }
    /// Kind of particle `i` (`None` past the end).
    pub fn kind(&self, i: usize) -> Option<Kind> {
        (i < self.parts.len).then(|| self.parts.kind[i])
    }
    /// Whether particle `i` is a free-surface particle after the last step.
    pub fn is_surface(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & SURFACE != 0
    }
    /// Whether particle `i` was flagged as free surface in the last step
    /// although its neighbours surround it ([`StepReport::surface_enclosed`]).
    pub fn is_enclosed_surface(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & ENCLOSED != 0
    }
    /// Whether particle `i`'s pressure was negative in the last step's
    /// solve and clamped to 0 ([`StepReport::clamped`]).
    pub fn is_clamped(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & CLAMPED != 0
    }
    /// Whether particle `i` is still in the computation.
    pub fn is_active(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.active(i)
    }
    /// Count of particles of `kind`.
    pub fn count(&self, kind: Kind) -> usize {
        self.parts.kind[..self.parts.len]
            .iter()
            .filter(|k| **k == kind)
            .count()
    }
    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// The gauges.
    pub fn gauges(&self) -> &[Gauge] {
        &self.gauges
    }
    /// Simulated time (s).
    pub fn time(&self) -> f32 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u32 {
        self.steps
    }
    /// Report of the last step.
    pub fn last_report(&self) -> StepReport {
        self.last
    }
    /// Lattice constants of the small radius (number density, gradient).
    pub fn lattice_small(&self) -> Lattice {
        self.small
    }
    /// Lattice constants of the Laplacian radius.
    pub fn lattice_lap(&self) -> Lattice {
        self.lap
    }
    /// The neighbour grid.
    #[cfg(feature = "internals")]
    pub fn grid(&self) -> &Grid<N> {
        &self.grid
    }
    /// The PPE matrix of the last step.
    #[cfg(feature = "internals")]
    pub fn matrix(&self) -> &Csr<N, M> {
        &self.a
    }

    /// Sets particle `i`'s velocity (for initial conditions and tests).
    pub fn set_velocity(&mut self, i: usize, u: f32, v: f32) -> Result<(), Error> {
        if i >= self.parts.len {
            return Err(Error::InvalidParameter {
                name: Param::Particle,
                reason: "index past the end",
            });
        }
        self.parts.u[i] = u;
        self.parts.v[i] = v;
        Ok(())
    }

    /// Sets particle `i`'s position (for tests; rigid particles are rebuilt
    /// from their body at the end of each step).
    pub fn set_position(&mut self, i: usize, x: f32, y: f32) -> Result<(), Error> {
        if i >= self.parts.len {
            return Err(Error::InvalidParameter {
                name: Param::Particle,
                reason: "index past the end",
            });
        }
        self.parts.x[i] = x;
        self.parts.y[i] = y;
        Ok(())
    }

    /// The densities of the PPE and the correction ([`ppe::Densities`]).
    fn densities(&self) -> ppe::Densities {
        let mut body = [self.cfg.rho; MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            body[k] = b.density(self.cfg.rho);
        }
        ppe::Densities {
            rho: self.cfg.rho,
            body,
        }
    }

    #[inline(always)]
    fn moves_freely(&self, i: usize) -> bool {
        moves_freely(&self.parts, &self.bodies, i)
    }

    /// Bins all active particles. Fluid particles outside the domain are
    /// deactivated and counted; a body particle outside is an error.
    pub fn rebin(&mut self) -> Result<(), Error> {
        self.check_configured()?;
        let len = self.parts.len;
        let flags = &mut self.parts.flags;
        let kinds = &self.parts.kind;
        let mut bad_body: Option<usize> = None;
        let mut dropped = 0u32;
        // First pass: find leavers (binning reads flags, so mark afterwards).
        {
            let (x, y) = (&self.parts.x, &self.parts.y);
            let g = &mut self.grid;
            let fl: &[u8] = &flags[..];
            // Collect out-of-domain particles into the scratch vector `z`.
            let outs = &mut self.work.d;
            let mut nout = 0usize;
            g.bin(
                x,
                y,
                len,
                |i| fl[i] & ACTIVE != 0,
                |i| {
                    outs[nout] = i as f32;
                    nout += 1;
                },
            );
            for &o in &outs[..nout] {
                let i = o as usize;
                match kinds[i] {
                    Kind::Rigid | Kind::Wall | Kind::Dummy => {
                        if bad_body.is_none() {
                            bad_body = Some(i);
                        }
                    }
                    Kind::Fluid => {
                        flags[i] &= !(ACTIVE | SURFACE | UNKNOWN);
                        dropped += 1;
                    }
                }
            }
        }
        self.out_count += dropped;
        if let Some(i) = bad_body {
            return Err(Error::OutOfDomain { particle: i });
        }
        Ok(())
    }

    // -------------------------------------------------------------------- step

    /// Advances one time step. See the module docs for the sequence.
    pub fn step(&mut self) -> Result<StepReport, Error> {
        self.step_observed(|_| {})
    }

    /// [`Solver::step`] with the step at most `max_dt` (s), so that a run
    /// can end exactly at its end time: `step_within(end - time)`. A
    /// `max_dt` that is not a positive finite number leaves the step as
    /// eq. (20) sets it.
    pub fn step_within(&mut self, max_dt: f32) -> Result<StepReport, Error> {
        self.step_impl(max_dt, |_| {})
    }

    /// [`Solver::step`], calling `mark(phase)` as each phase ends (for
    /// timing by the caller; the core has no clock).
    pub fn step_observed(&mut self, mark: impl FnMut(Phase)) -> Result<StepReport, Error> {
        self.step_impl(f32::INFINITY, mark)
    }

    /// [`Solver::step_within`] and [`Solver::step_observed`] at once: a step of
    /// at most `max_dt` (s), calling `mark(phase)` as each phase ends.
    pub fn step_within_observed(
        &mut self,
        max_dt: f32,
        mark: impl FnMut(Phase),
    ) -> Result<StepReport, Error> {
        self.step_impl(max_dt, mark)
    }

    fn step_impl(&mut self, max_dt: f32, mut mark: impl FnMut(Phase)) -> Result<StepReport, Error> {
        self.check_configured()?;
        // A non-finite state (e.g. set by the caller) is reported, not
        // silently dropped as out of the domain.
        self.check_finite()?;
        let (dt, umax) = self.time_step(max_dt)?;
        self.predict(dt)?;
        mark(Phase::Explicit);
        self.find_neighbours(dt)?;
        mark(Phase::Neighbours);
        let (surface, surface_enclosed) = self.density_and_surface();
        mark(Phase::Density);
        let entries = self.assemble(dt)?;
        mark(Phase::Assembly);
        let (unknowns, rep, cached, products, clamped) = self.solve_ppe(dt)?;
        mark(Phase::Solve);
        if !rep.converged && self.cfg.require_convergence {
            return Err(Error::SolverNotConverged {
                step: self.steps + 1,
                iterations: rep.iterations,
                residual: rep.residual,
            });
        }
        // Correction (10)-(12), then particle shifting.
        self.correct(dt);
        if let Some(sh) = self.cfg.shifting {
            self.shift(sh.coefficient)?;
        }
        self.restore_bodies(dt);
        self.gravity_work(dt);
        self.time += dt;
        self.steps += 1;
        // Gauges and checks.
        for g in self.gauges.iter_mut() {
            g.update(&self.parts.p, dt, self.time, self.steps);
        }
        self.check_finite()?;
        if self.cfg.contact_courant > 0.0 {
            self.track_wetting();
        }
        mark(Phase::Rest);
        self.last = StepReport {
            step: self.steps,
            time: self.time,
            dt,
            u_max: umax,
            iterations: rep.iterations,
            residual: rep.residual,
            converged: rep.converged,
            unknowns,
            entries,
            surface,
            surface_enclosed,
            clamped,
            out_of_domain: self.out_count,
            coefficients_cached: cached,
            products,
        };
        Ok(self.last)
    }

    /// Phase 1, the time step (20): `dt = min(dt_max, C l0 / u_max)` over
    /// the moving particles, `C_b l0 / |u_body|` while a body is near the
    /// water, the explicit viscosity's limit and the caller's `max_dt`.
    /// Returns `dt` and `u_max`.
    fn time_step(&self, max_dt: f32) -> Result<(f32, f32), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        let l0 = cfg.l0;
        let (mut umax, mut ubody) = (0.0f32, 0.0f32);
        for i in 0..len {
            let k = self.parts.kind[i];
            if self.parts.active(i) && (k == Kind::Fluid || k == Kind::Rigid) {
                let (u, v) = (self.parts.u[i], self.parts.v[i]);
                umax = maxf(umax, u * u + v * v);
                if k == Kind::Rigid {
                    ubody = maxf(ubody, u * u + v * v);
                }
            }
        }
        let umax = sqrtf(umax);
        let mut dt = cfg.dt_max;
        if umax > 0.0 {
            let c = cfg.courant * l0 / umax;
            if c < dt {
                dt = c;
            }
        }
        // The contact step: once a body is wet, its contact point (while
        // it wets) or nothing (once wetted) replaces `body_courant`.
        let mut contact = false;
        if cfg.contact_courant > 0.0 && ubody > 0.0 {
            let ub = sqrtf(ubody);
            for w in self.wetting.iter().take(self.bodies.len()) {
                if w.span.is_none() {
                    continue;
                }
                contact = true;
                if !w.wetting() {
                    continue;
                }
                let c = match w.speed() {
                    Some(uc) => cfg.contact_courant * l0 / maxf(uc, ub),
                    // Not measured yet (the first contact): the body's own.
                    None if cfg.body_courant > 0.0 => cfg.body_courant * l0 / ub,
                    None => dt,
                };
                if c < dt {
                    dt = c;
                }
            }
            // Growth by at most `APPROACH` a step: the divergence source
            // goes as 1/dt (see the approach below).
            let grow = self.last.dt * (1.0 + APPROACH);
            if contact && self.last.dt > 0.0 && grow < dt {
                dt = grow;
            }
        }
        if !contact && cfg.body_courant > 0.0 && ubody > 0.0 {
            let ub = sqrtf(ubody);
            let c = cfg.body_courant * l0 / ub;
            if c < dt {
                let margin = cfg.re_lap * l0 + dt * (umax + ub);
                if self.body_near_fluid(margin) {
                    dt = c;
                } else {
                    // On the approach the step shrinks towards `c` by at
                    // most `APPROACH` of itself a step, reaching it as the
                    // gap reaches the margin: a sudden four-fold cut of
                    // `dt` scales the non-hydrostatic part of the pressure
                    // (the divergence source goes as 1/dt) four-fold in one
                    // step, which pulled the whole plate tank negative for
                    // that step (8411 of 10 000 pressures clamped at 33.9 ms).
                    let ramp = c + APPROACH * (self.body_gap() - margin) / ub;
                    if ramp < dt {
                        dt = ramp;
                    }
                }
            }
        }
        if cfg.nu > 0.0 {
            // Explicit viscosity is stable for nu dt / l0^2 below ~0.2.
            let dv = 0.2 * l0 * l0 / cfg.nu;
            if dv < dt {
                dt = dv;
            }
        }
        if max_dt.is_finite() && max_dt > 0.0 && max_dt < dt {
            dt = max_dt;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::NonFinite {
                step: self.steps,
                particle: 0,
                field: Field::Dt,
            });
        }
        // A step the f32 clock cannot register would repeat for ever.
        if self.time + dt == self.time {
            return Err(Error::Stalled {
                step: self.steps,
                time: self.time,
                dt,
            });
        }

        Ok((dt, umax))
    }

    /// Phase 2, the explicit part (8): viscosity and gravity give `u*`, then
    /// `r* = r + dt u*`; forced bodies move at their prescribed velocity.
    fn predict(&mut self, dt: f32) -> Result<(), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        if cfg.nu > 0.0 {
            self.rebin()?;
            self.viscosity(dt);
        }
        for i in 0..len {
            if !self.parts.active(i) || !self.moves_freely(i) {
                continue;
            }
            let p = &mut self.parts;
            p.u[i] += dt * cfg.gx;
            p.v[i] += dt * cfg.gy;
            p.x[i] += dt * p.u[i];
            p.y[i] += dt * p.v[i];
        }
        for b in 0..self.bodies.len() {
            if let Motion::Forced { vx, vy } = self.bodies[b].spec.motion {
                let body = self.bodies[b];
                for i in body.start..body.start + body.count {
                    let p = &mut self.parts;
                    p.u[i] = vx;
                    p.v[i] = vy;
                    p.x[i] += dt * vx;
                    p.y[i] += dt * vy;
                }
            }
        }
        Ok(())
    }

    /// Phase 3, the neighbours at `r*`, with the optional collision model.
    fn find_neighbours(&mut self, dt: f32) -> Result<(), Error> {
        let cfg = self.cfg;
        let l0 = cfg.l0;
        self.rebin()?;
        if let Some(c) = cfg.collision {
            if self.collide(dt, c.distance * l0, c.restitution) {
                self.rebin()?;
            }
        }
        Ok(())
    }

    /// Phase 4, the number density `n*` (5), the divergence of `u*` for the
    /// divergence and mixed sources, and the free surface (19). Returns the
    /// number of surface particles.
    fn density_and_surface(&mut self) -> (u32, u32) {
        let cfg = self.cfg;
        let len = self.parts.len;
        let l0 = cfg.l0;
        let re_s = cfg.re_small * l0;
        let threshold = cfg.beta * self.small.n0;
        let mixed = cfg.source == crate::config::Source::Mixed;
        let divergence = cfg.source == crate::config::Source::Divergence;
        // Each particle's number density, divergence and surface test, into
        // `n`, `work.q` (div u*, for the assembly) and `work.r` (1 on the
        // surface): independent per particle, so the halves of the particles
        // may run on two threads (see `par`); the flags follow in order.
        let parts = &mut self.parts;
        let (grid, small) = (&self.grid, &self.small);
        let Particles {
            x,
            y,
            u,
            v,
            n: nd,
            kind,
            flags,
            ..
        } = parts;
        let (x, y, u, v, kind, flags) = (&x[..], &y[..], &u[..], &v[..], &kind[..], &flags[..]);
        let outputs = (
            &mut nd[..len],
            &mut self.work.q[..len],
            &mut self.work.r[..len],
        );
        crate::par::halves(outputs, |rows, (n_out, q_out, s_out)| {
            let active = |j: usize| flags[j] & ACTIVE != 0;
            for (o, i) in rows.enumerate() {
                if !active(i) {
                    // Left as they were (the serial loop's behaviour).
                    continue;
                }
                // The divergence of u* for the mixed and divergence sources.
                // The divergence source uses the gradient's neighbours (no
                // dummies), so that its `D` is the adjoint of the pairwise
                // gradient (see `ppe::Projection`). One pass gives both.
                let (n, div) = if (mixed || divergence) && kind[i] != Kind::Dummy {
                    operators::density_and_divergence(
                        grid,
                        x,
                        y,
                        u,
                        v,
                        i,
                        re_s,
                        small.n0,
                        active,
                        |j| active(j) && (mixed || kind[j].in_pressure_terms()),
                    )
                } else {
                    (operators::number_density(grid, x, y, i, re_s, active), 0.0)
                };
                // 0 off the surface, 1 on it; 2 on it but surrounded (a
                // diagnostic of a surface test that flags the bulk,
                // `ENCLOSED`).
                let candidate = n < threshold && (cfg.wall_surface || kind[i] != Kind::Wall);
                let surrounded = || operators::surrounded(grid, x, y, i, re_s, active);
                let test = match cfg.surface {
                    _ if !candidate => 0.0,
                    SurfaceTest::Enclosure => {
                        // A body's particles fill their sectors once the
                        // particle touches the body (one of them within
                        // the first ring), not across an air gap.
                        let r2_touch = (ENCLOSURE_TOUCH * l0) * (ENCLOSURE_TOUCH * l0);
                        let body = |j: usize| active(j) && kind[j] == Kind::Rigid;
                        let touching = operators::sectors(grid, x, y, i, re_s, |j, r2| {
                            body(j) && r2 < r2_touch
                        }) != 0;
                        let mask = operators::sectors(grid, x, y, i, re_s, |j, _| {
                            active(j) && (touching || kind[j] != Kind::Rigid)
                        });
                        if operators::widest_gap(mask) >= ENCLOSURE_GAP {
                            1.0
                        } else {
                            0.0
                        }
                    }
                    SurfaceTest::Distribution { threshold }
                        if !one_sided(grid, x, y, i, re_s, threshold * l0, active) =>
                    {
                        0.0
                    }
                    _ if surrounded() => 2.0,
                    _ => 1.0,
                };
                n_out[o] = n;
                q_out[o] = div;
                s_out[o] = test;
            }
        });
        let p = &mut self.parts;
        let (mut surface, mut enclosed) = (0u32, 0u32);
        for i in 0..len {
            if !p.active(i) {
                continue;
            }
            let mut f = p.flags[i] & !(SURFACE | UNKNOWN | ENCLOSED | CLAMPED);
            if p.kind[i] != Kind::Dummy {
                let test = self.work.r[i];
                if test != 0.0 {
                    f |= SURFACE;
                    surface += 1;
                    if test > 1.0 {
                        f |= ENCLOSED;
                        enclosed += 1;
                    }
                } else {
                    f |= UNKNOWN;
                }
            }
            p.flags[i] = f;
        }
        (surface, enclosed)
    }

    /// Phase 5, the PPE (9) after its assembly ([`Solver::assemble`]):
    /// pressures of the non-unknowns set to 0, the solve, negative pressures
    /// clamped when configured. Returns the unknowns, the solve's report,
    /// whether the projection's coefficients were cached and the operator
    /// products taken.
    #[allow(clippy::type_complexity)]
    fn solve_ppe(&mut self, dt: f32) -> Result<(u32, ppe::SolveReport, bool, u32, u32), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        let mut unknowns = 0u32;
        for i in 0..len {
            if self.parts.flags[i] & UNKNOWN != 0 {
                unknowns += 1;
            } else {
                self.parts.p[i] = 0.0;
            }
        }
        let (rep, cached, products) = self.solve_pressure(dt)?;
        let mut clamped = 0u32;
        if cfg.clamp_negative {
            let p = &mut self.parts;
            for (pi, f) in p.p[..len].iter_mut().zip(p.flags[..len].iter_mut()) {
                if *pi < 0.0 {
                    *pi = 0.0;
                    *f |= CLAMPED;
                    clamped += 1;
                }
            }
        }
        Ok((unknowns, rep, cached, products, clamped))
    }

    /// Phase 7, the bodies: free ones made rigid again (13)-(18), forced
    /// ones moved along their velocity.
    fn restore_bodies(&mut self, dt: f32) {
        let l0 = self.cfg.l0;
        for b in 0..self.bodies.len() {
            let p = &mut self.parts;
            let body = &mut self.bodies[b];
            if body.is_free() {
                body.project(l0, dt, &mut p.x, &mut p.y, &mut p.u, &mut p.v);
            } else {
                body.advance_forced(l0, dt, &mut p.x, &mut p.y, &mut p.u, &mut p.v);
            }
        }
    }

    /// The work of gravity on the fluid over the step, with the final
    /// velocities (see [`crate::energy`]).
    fn gravity_work(&mut self, dt: f32) {
        let cfg = self.cfg;
        let len = self.parts.len;
        let m = self.particle_mass(cfg.rho);
        let mut wg = 0.0f64;
        for i in 0..len {
            let p = &self.parts;
            if p.active(i) && p.kind[i] == Kind::Fluid {
                wg += (cfg.gx * p.u[i] + cfg.gy * p.v[i]) as f64;
            }
        }
        self.work_done.gravity += m * dt as f64 * wg;
    }

    fn check_finite(&self) -> Result<(), Error> {
        let p = &self.parts;
        for i in 0..p.len {
            if !p.active(i) {
                continue;
            }
            let fields = [
                (p.x[i], Field::X),
                (p.y[i], Field::Y),
                (p.u[i], Field::U),
                (p.v[i], Field::V),
                (p.p[i], Field::P),
            ];
            for (v, f) in fields {
                if !v.is_finite() {
                    return Err(Error::NonFinite {
                        step: self.steps,
                        particle: i,
                        field: f,
                    });
                }
            }
        }
        Ok(())
    }

    /// Viscous term `nu <lap u>` (6) with the small radius, added to fluid
    /// velocities (walls at rest give no slip).
    fn viscosity(&mut self, dt: f32) {
        let cfg = self.cfg;
        let re = cfg.re_small * cfg.l0;
        let lambda = self.small.lambda * cfg.l0 * cfg.l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let include =
            |j: usize| self.parts.flags[j] & ACTIVE != 0 && self.parts.kind[j].in_pressure_terms();
        for i in 0..len {
            let p = &self.parts;
            if !(p.active(i) && p.kind[i] == Kind::Fluid) {
                self.work.r[i] = 0.0;
                self.work.q[i] = 0.0;
                continue;
            }
            self.work.r[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.u, i, re, n0, lambda, include);
            self.work.q[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.v, i, re, n0, lambda, include);
        }
        for i in 0..len {
            self.parts.u[i] += dt * cfg.nu * self.work.r[i];
            self.parts.v[i] += dt * cfg.nu * self.work.q[i];
        }
    }

    /// Collision model: for each moving particle, every approaching pair
    /// closer than `dist` loses `(1 + e)` times its normal relative velocity,
    /// shared by mass (walls, dummies and forced bodies are immovable). New
    /// velocities are computed from the old ones for all particles first, so
    /// the result does not depend on the pair order. Returns whether any
    /// particle was changed.
    fn collide(&mut self, dt: f32, dist: f32, e: f32) -> bool {
        let len = self.parts.len;
        let mut any = false;
        let d = self.densities();
        for i in 0..len {
            let p = &self.parts;
            self.work.r[i] = p.u[i];
            self.work.q[i] = p.v[i];
            if !p.active(i) || !self.moves_freely(i) {
                continue;
            }
            let mi = d.of(p.kind[i], p.body[i]);
            let (ui, vi) = (p.u[i], p.v[i]);
            let (mut nu, mut nv) = (ui, vi);
            let this = &*self;
            self.grid
                .for_each_neighbour(&p.x, &p.y, i, dist, |j, dx, dy, r2| {
                    if p.flags[j] & ACTIVE == 0 || r2 <= 0.0 {
                        return;
                    }
                    // Two particles of one body never collide with each other.
                    if p.kind[i] == Kind::Rigid
                        && p.kind[j] == Kind::Rigid
                        && p.body[i] == p.body[j]
                    {
                        return;
                    }
                    let r = sqrtf(r2);
                    let (ex, ey) = (dx / r, dy / r);
                    let vn = (ui - p.u[j]) * ex + (vi - p.v[j]) * ey;
                    if vn > 0.0 {
                        let share = if this.moves_freely(j) {
                            let mj = d.of(p.kind[j], p.body[j]);
                            mj / (mi + mj)
                        } else {
                            1.0
                        };
                        let k = (1.0 + e) * share * vn;
                        nu -= k * ex;
                        nv -= k * ey;
                    }
                });
            if nu != ui || nv != vi {
                any = true;
            }
            self.work.r[i] = nu;
            self.work.q[i] = nv;
        }
        if any {
            let m = self.particle_mass(self.cfg.rho);
            let p = &mut self.parts;
            let mut de = 0.0f64;
            for i in 0..len {
                let (nu, nv) = (self.work.r[i], self.work.q[i]);
                if nu != p.u[i] || nv != p.v[i] {
                    if p.kind[i] == Kind::Fluid {
                        de += ke2(nu, nv) - ke2(p.u[i], p.v[i]);
                    }
                    p.x[i] += dt * (nu - p.u[i]);
                    p.y[i] += dt * (nv - p.v[i]);
                    p.u[i] = nu;
                    p.v[i] = nv;
                }
            }
            self.work_done.collision += 0.5 * m * de;
        }
        any
    }

    /// Assembles the PPE (see `mps_core::ppe`). Returns the off-diagonal
    /// entries used.
    fn assemble(&mut self, dt: f32) -> Result<u32, Error> {
        let cfg = self.cfg;
        let l0 = cfg.l0;
        let re = cfg.re_lap * l0;
        let coef = self.lap_coef();
        let inv_dt2 = 1.0 / (dt * dt);
        let comp = cfg.compressibility / (dt * dt);
        let store = M > 0;
        let n0s = self.small.n0;
        let src = cfg.relaxation * inv_dt2;
        let len = self.parts.len;
        let mixed = cfg.source == crate::config::Source::Mixed;
        let divergence = cfg.source == crate::config::Source::Divergence;
        let src_div = if cfg.density_time > 0.0 {
            1.0 / (self.small.strain * cfg.density_time * dt)
        } else {
            cfg.relaxation * inv_dt2 / self.small.strain
        };
        // Densities into scratch, to keep the pair loop cheap.
        let d = self.densities();
        for i in 0..len {
            self.work.d[i] = d.of(self.parts.kind[i], self.parts.body[i]);
        }
        let (p, grid, bodies) = (&self.parts, &self.grid, &self.bodies);
        let (rho, div_u) = (&self.work.d, &self.work.q);
        // Rows are independent: `Csr::build` may build its halves on two
        // threads (the same slots, see there).
        self.a.build(len, &mut self.b[..len], |rows, a, b_out| {
            for (o, i) in rows.enumerate() {
                if p.flags[i] & UNKNOWN == 0 {
                    b_out[o] = 0.0;
                    a.end_row(i, 1.0, 1.0)?;
                    continue;
                }
                let rho_i = rho[i];
                let mut sum = 0.0f32;
                let mut dirichlet = 0.0f32;
                let (runs, nr) = grid.runs(grid.cell_of(i), grid.reach(re));
                let (xi, yi) = (p.x[i], p.y[i]);
                let r2max = re * re;
                for &(s, e) in &runs[..nr] {
                    for k in s..e {
                        let j = grid.sorted(k);
                        if j == i {
                            continue;
                        }
                        let fj = p.flags[j];
                        if fj & ACTIVE == 0 || !p.kind[j].in_pressure_terms() {
                            continue;
                        }
                        let dx = p.x[j] - xi;
                        let dy = p.y[j] - yi;
                        let r2 = dx * dx + dy * dy;
                        if !(r2 < r2max) {
                            continue;
                        }
                        let a_ij = ppe::pair_coefficient(coef, r2, re, rho_i, rho[j]);
                        sum += a_ij;
                        if fj & UNKNOWN == 0 {
                            dirichlet += a_ij;
                        } else if store {
                            a.push(j, a_ij)?;
                        }
                    }
                }
                let diag = sum + comp;
                let mut bi = if divergence {
                    // The density term corrects the positions of the
                    // particles that the pressure moves; a wall or a forced
                    // body does not move, and its own number density says
                    // nothing of the fluid.
                    let e = if moves_freely(p, bodies, i) {
                        (p.n[i] - n0s) / n0s
                    } else {
                        0.0
                    };
                    src_div * e - div_u[i] / dt + comp * p.p[i]
                } else {
                    src * (p.n[i] - n0s) / n0s
                };
                if mixed {
                    // -(1/dt) div u*, in the density-divided form of (9),
                    // and the compressibility as a rate: alpha (P - P^n)/dt^2
                    // (P^n is still in `p` here).
                    bi -= div_u[i] / dt;
                    bi += comp * p.p[i];
                }
                if diag > 0.0 {
                    b_out[o] = bi;
                    a.end_row(i, diag, dirichlet + comp)?;
                } else {
                    // Isolated with no compressibility: behave as Dirichlet.
                    b_out[o] = 0.0;
                    a.end_row(i, 1.0, 1.0)?;
                }
            }
            Ok(())
        })?;
        Ok(self.a.entries() as u32)
    }

    /// `2d / (lambda n0)` of the Laplacian (6) (1/m^2).
    fn lap_coef(&self) -> f32 {
        let l0 = self.cfg.l0;
        2.0 * operators::DIM / (self.lap.lambda * l0 * l0 * self.lap.n0)
    }

    /// Solves the pressure equation with the configured operator (the
    /// Laplacian assembled or matrix-free, or the projection around it).
    fn solve_pressure(&mut self, dt: f32) -> Result<(ppe::SolveReport, bool, u32), Error> {
        let cfg = self.cfg;
        let l0 = cfg.l0;
        let len = self.parts.len;
        let comp = cfg.compressibility / (dt * dt);
        let densities = self.densities();
        let mut free = [false; MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            free[k] = b.is_free();
        }
        let blend = match cfg.operator {
            crate::config::PpeOperator::Laplacian => None,
            crate::config::PpeOperator::Projection { blend } => Some(blend),
        };
        // The projection operator's particle data, built where the borrows
        // allow (before the diagonal is set, and again for the solve).
        macro_rules! projection_parts {
            ($p:expr) => {
                ppe::ProjectionParts {
                    grid: &self.grid,
                    x: &$p.x,
                    y: &$p.y,
                    flags: &$p.flags,
                    kind: &$p.kind,
                    body: &$p.body,
                    densities,
                    free,
                    re: cfg.re_small * l0,
                    c0: operators::DIM / self.small.n0,
                    rows: len,
                    cache: None,
                }
            };
        }
        // The projection's coefficients are evaluated once per solve into
        // the matrix slots the Laplacian leaves free, when they fit (else
        // at every product; the same bits either way).
        let mut cached = None;
        if let Some(blend) = blend {
            let p = &self.parts;
            let (lap, col, val) = self.a.split_spare();
            cached = projection_parts!(p).fill_cache(col, val);
            // The blended diagonal replaces the Laplacian's (the products
            // of the Laplacian read their own row data, not this diagonal).
            let mut parts = projection_parts!(p);
            if let Some(fill) = cached {
                parts = parts.with_cache(col, val, fill);
            }
            let lap_diag = ppe::Operator::diag(&lap);
            parts.blended_diag(blend, comp, lap_diag, &mut self.work.r[..len]);
            self.a.set_diag(&self.work.r[..len]);
        }
        let p = &mut self.parts;
        let (lap, col, val) = self.a.split_spare();
        let (slots, row_slots) = cached.map_or((0, 0), |f| (f.slots, f.row_slots));
        let (cache_col, coarse_col) = col.split_at_mut(slots);
        let (cache_val, coarse_val) = val.split_at_mut(slots);
        let (cache_val, scratch) = cache_val.split_at_mut(row_slots);
        let mut parts = projection_parts!(p);
        if let Some(fill) = cached {
            parts = parts.with_cache(cache_col, cache_val, fill);
        }
        let (b, x, work) = (&self.b[..], &mut p.p[..], &mut self.work);
        let grid = &self.grid;
        let flags = &p.flags[..];
        #[allow(clippy::too_many_arguments)]
        fn run<const N: usize, A: ppe::Operator>(
            c: &Config,
            op: &A,
            grid: &Grid<N>,
            flags: &[u8],
            spare: (&mut [u16], &mut [f32]),
            b: &[f32],
            x: &mut [f32],
            w: &mut ppe::Work<N>,
        ) -> Result<(ppe::SolveReport, u32), Error> {
            let (tol, max) = (c.tolerance, c.max_iterations);
            use ppe::Operator;
            let op = &ppe::Counted::new(op);
            if c.solver != crate::config::LinearSolverKind::PcgCoarse {
                let r = ppe::solve(c.solver, op, b, x, w, tol, max);
                return Ok((r, op.count()));
            }
            // The probing products use `d` and `q`, which the solve
            // overwrites anyway.
            let n = op.rows();
            let (d, q) = (&mut w.d[..n], &mut w.q[..n]);
            let mut coarse = coarse::Coarse::build(op, grid, flags, spare.0, spare.1, d, q)?;
            let diag = op.diag();
            let r = ppe::pcg_with(op, b, x, w, tol, max, |r, z| coarse.apply(diag, r, z));
            Ok((r, op.count()))
        }
        let spare = (coarse_col, coarse_val);
        let report = if M == 0 {
            // Matrix-free mode: the operator is recomputed from positions.
            let op = ppe::MatrixFree {
                grid: &self.grid,
                x: &p.x,
                y: &p.y,
                flags: &p.flags,
                kind: &p.kind,
                body: &p.body,
                densities,
                re: cfg.re_lap * l0,
                coef: 2.0 * operators::DIM / (self.lap.lambda * l0 * l0 * self.lap.n0),
                comp,
                diag: ppe::Operator::diag(&lap),
                rows: len,
            };
            match blend {
                None => run(&cfg, &op, grid, flags, spare, b, x, work),
                Some(blend) => {
                    let op = ppe::Projection::new(parts, &op, blend, comp, scratch);
                    run(&cfg, &op, grid, flags, spare, b, x, work)
                }
            }
        } else {
            match blend {
                None => run(&cfg, &lap, grid, flags, spare, b, x, work),
                Some(blend) => {
                    let op = ppe::Projection::new(parts, &lap, blend, comp, scratch);
                    run(&cfg, &op, grid, flags, spare, b, x, work)
                }
            }
        }?;
        Ok((report.0, cached.is_some(), report.1))
    }

    /// Correction (10)-(12) for fluid and free-body particles; the pressure
    /// force on every body, and the energy terms of the correction.
    fn correct(&mut self, dt: f32) {
        let cfg = self.cfg;
        let l0 = cfg.l0;
        let re = cfg.re_small * l0;
        let n0 = self.small.n0;
        let form = cfg.gradient;
        let len = self.parts.len;
        let (p, grid, bodies) = (&self.parts, &self.grid, &self.bodies);
        let in_terms = |j: usize| p.flags[j] & ACTIVE != 0 && p.kind[j].in_pressure_terms();
        if form == GradientForm::Stabilised {
            // P^ of every particle, into scratch (`d` is free here).
            crate::par::halves(&mut self.work.d[..len], |rows, out| {
                for (o, i) in rows.enumerate() {
                    out[o] = if p.active(i) {
                        operators::neighbour_min(grid, &p.x, &p.y, &p.p, i, re, in_terms)
                    } else {
                        p.p[i]
                    };
                }
            });
        }
        // The pressure gradient of each active rigid or free particle, into
        // `work.r` and `work.q` (0 elsewhere): independent per particle, so
        // the halves may run on two threads (see `par`).
        let pmin = &self.work.d;
        let grads = (&mut self.work.r[..len], &mut self.work.q[..len]);
        crate::par::halves(grads, |rows, (gx_out, gy_out)| {
            for (o, i) in rows.enumerate() {
                let moved = p.kind[i] == Kind::Rigid || moves_freely(p, bodies, i);
                let (gx, gy) = if p.active(i) && moved {
                    operators::gradient(grid, &p.x, &p.y, &p.p, pmin, i, re, n0, form, in_terms)
                } else {
                    (0.0, 0.0)
                };
                gx_out[o] = gx;
                gy_out[o] = gy;
            }
        });
        // Pressure force on each body: -V sum grad P over its particles, in
        // particle order; the velocity change -dt grad P / rho of the free.
        let mut force = [(0.0f64, 0.0f64); MAX_BODIES];
        let vol = l0 * l0;
        let d = self.densities();
        for i in 0..len {
            let (gx, gy) = (self.work.r[i], self.work.q[i]);
            self.work.r[i] = 0.0;
            self.work.q[i] = 0.0;
            let p = &self.parts;
            let rigid = p.kind[i] == Kind::Rigid;
            let free = self.moves_freely(i);
            if !p.active(i) || !(free || rigid) {
                continue;
            }
            if rigid {
                let f = &mut force[p.body[i] as usize];
                f.0 -= (vol * gx) as f64;
                f.1 -= (vol * gy) as f64;
            }
            if free {
                let k = -dt / d.of(p.kind[i], p.body[i]);
                self.work.r[i] = k * gx;
                self.work.q[i] = k * gy;
            }
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            b.fx = force[k].0 as f32;
            b.fy = force[k].1 as f32;
            if let crate::rigid::Motion::Forced { vx, vy } = b.spec.motion {
                // The body pushes the fluid with -F while moving at (vx, vy).
                self.work_done.forced -=
                    dt as f64 * (vx as f64 * force[k].0 + vy as f64 * force[k].1);
            }
        }
        let m = self.particle_mass(cfg.rho);
        let p = &mut self.parts;
        let mut de = 0.0f64;
        for i in 0..len {
            let (du, dv) = (self.work.r[i], self.work.q[i]);
            if p.kind[i] == Kind::Fluid && p.active(i) {
                de -= ke2(p.u[i], p.v[i]);
            }
            p.u[i] += du;
            p.v[i] += dv;
            p.x[i] += dt * du;
            p.y[i] += dt * dv;
            if p.kind[i] == Kind::Fluid && p.active(i) {
                de += ke2(p.u[i], p.v[i]);
            }
        }
        self.work_done.pressure += 0.5 * m * de;
    }

    /// The bounding box `(x0, y0, x1, y1)` of body `b`'s particles, or
    /// `None` when none of them moves (a body at rest gates no step).
    fn moving_box(&self, b: &Body) -> Option<(f32, f32, f32, f32)> {
        let p = &self.parts;
        let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
        let mut moving = false;
        for i in b.start..b.start + b.count {
            x0 = crate::math::minf(x0, p.x[i]);
            x1 = maxf(x1, p.x[i]);
            y0 = crate::math::minf(y0, p.y[i]);
            y1 = maxf(y1, p.y[i]);
            moving |= p.u[i] != 0.0 || p.v[i] != 0.0;
        }
        moving.then_some((x0, y0, x1, y1))
    }

    /// Whether a moving body's particles come within `margin` (m) of an
    /// active fluid particle: the bounding box of each moving body, grown by
    /// `margin`, holds one. Gates [`Config::body_courant`] to the contact,
    /// where it is needed; a body in the air or at rest keeps the step of (20).
    fn body_near_fluid(&self, margin: f32) -> bool {
        let p = &self.parts;
        for b in self.bodies.iter() {
            let Some((x0, y0, x1, y1)) = self.moving_box(b) else {
                continue;
            };
            let (x0, y0, x1, y1) = (x0 - margin, y0 - margin, x1 + margin, y1 + margin);
            for i in 0..p.len {
                if p.kind[i] == Kind::Fluid
                    && p.active(i)
                    && p.x[i] >= x0
                    && p.x[i] <= x1
                    && p.y[i] >= y0
                    && p.y[i] <= y1
                {
                    return true;
                }
            }
        }
        false
    }

    /// Updates each moving body's [`crate::contact::Wetting`] from the
    /// positions at the end of a step (the grid is binned on the predicted
    /// ones, within a spacing of them: the wet radius stays well inside a
    /// cell).
    fn track_wetting(&mut self) {
        let l0 = self.cfg.l0;
        let radius = crate::contact::WET_RADIUS * l0;
        let p = &self.parts;
        let mut spans = [(None, (0.0f32, 0.0f32)); MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            if self.moving_box(b).is_none() {
                continue;
            }
            let (c, s) = (crate::math::cosf(b.angle), crate::math::sinf(b.angle));
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            let mut span: Option<(f32, f32)> = None;
            for i in b.start..b.start + b.count {
                let a = (p.x[i] - b.cx) * c + (p.y[i] - b.cy) * s;
                lo = crate::math::minf(lo, a);
                hi = maxf(hi, a);
                let mut wet = false;
                self.grid
                    .for_each_neighbour(&p.x, &p.y, i, radius, |j, _, _, _| {
                        wet |= p.kind[j] == Kind::Fluid && p.active(j);
                    });
                if wet {
                    span = Some(match span {
                        None => (a, a),
                        Some((s0, s1)) => (crate::math::minf(s0, a), maxf(s1, a)),
                    });
                }
            }
            spans[k] = (span, (lo, hi));
        }
        for (w, (span, extent)) in self.wetting.iter_mut().zip(spans.iter()) {
            w.update(*span, *extent, self.time, l0);
        }
    }

    /// Each body's wetting (tracked only when `contact_courant > 0`).
    pub fn wetting(&self) -> &[crate::contact::Wetting] {
        &self.wetting[..self.bodies.len()]
    }

    /// The smallest distance (m, in the max norm) from a moving body's
    /// bounding box to an active fluid particle; `f32::MAX` without one.
    fn body_gap(&self) -> f32 {
        let p = &self.parts;
        let mut gap = f32::MAX;
        for b in self.bodies.iter() {
            let Some((x0, y0, x1, y1)) = self.moving_box(b) else {
                continue;
            };
            for i in 0..p.len {
                if p.kind[i] == Kind::Fluid && p.active(i) {
                    let d = maxf(
                        maxf(x0 - p.x[i], p.x[i] - x1),
                        maxf(y0 - p.y[i], p.y[i] - y1),
                    );
                    gap = crate::math::minf(gap, maxf(d, 0.0));
                }
            }
        }
        gap
    }

    /// Particle shifting (see [`crate::config::Shifting`]), at the corrected
    /// positions `r^{n+1}`.
    fn shift(&mut self, coefficient: f32) -> Result<(), Error> {
        self.rebin()?;
        let cfg = self.cfg;
        let l0 = cfg.l0;
        let re = cfg.re_small * l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let k = coefficient * l0 * l0 / n0;
        let r2min = (re * crate::kernel::R_MIN_FRACTION) * (re * crate::kernel::R_MIN_FRACTION);
        // Particles whose neighbourhood holds a surface particle shift along
        // the surface only (`d` marks them: 1 near the surface).
        for i in 0..len {
            self.work.d[i] = 0.0;
        }
        for i in 0..len {
            let p = &self.parts;
            if p.flags[i] & SURFACE != 0 {
                self.work.d[i] = 1.0;
                let d = &mut self.work.d;
                self.grid
                    .for_each_neighbour(&p.x, &p.y, i, re, |j, _, _, _| d[j] = 1.0);
            }
        }
        for i in 0..len {
            self.work.r[i] = 0.0;
            self.work.q[i] = 0.0;
            let p = &self.parts;
            if !(p.active(i) && p.kind[i] == Kind::Fluid) {
                continue;
            }
            let (mut gx, mut gy) = (0.0f32, 0.0f32);
            self.grid
                .for_each_neighbour(&p.x, &p.y, i, re, |j, dx, dy, r2| {
                    if p.flags[j] & ACTIVE == 0 {
                        return;
                    }
                    let r2c = if r2 < r2min { r2min } else { r2 };
                    let f = re / (r2c * sqrtf(r2c));
                    gx += f * dx;
                    gy += f * dy;
                });
            let (mut sx, mut sy) = (-k * gx, -k * gy);
            if self.work.d[i] != 0.0 {
                let g2 = gx * gx + gy * gy;
                if g2 > 0.0 {
                    let a = (sx * gx + sy * gy) / g2;
                    sx -= a * gx;
                    sy -= a * gy;
                }
            }
            // At most a tenth of a spacing per step.
            let s2 = sx * sx + sy * sy;
            let lim = 0.1 * l0;
            if s2 > lim * lim {
                let f = lim / sqrtf(s2);
                sx *= f;
                sy *= f;
            }
            self.work.r[i] = sx;
            self.work.q[i] = sy;
        }
        let m = self.particle_mass(cfg.rho);
        let mut de = 0.0f64;
        let p = &mut self.parts;
        for i in 0..len {
            let (sx, sy) = (self.work.r[i], self.work.q[i]);
            if sx != 0.0 || sy != 0.0 {
                de -= (cfg.gx * sx + cfg.gy * sy) as f64;
                p.x[i] += sx;
                p.y[i] += sy;
            }
        }
        self.work_done.shifting += m * de;
        Ok(())
    }

    /// Mass of a particle of density `rho` per metre of depth (kg/m).
    fn particle_mass(&self, rho: f32) -> f64 {
        let l0 = self.cfg.l0 as f64;
        rho as f64 * l0 * l0
    }

    /// The energy budget now (see [`crate::energy`]).
    pub fn energy(&self) -> Energy {
        let cfg = &self.cfg;
        let (gx, gy) = (cfg.gx as f64, cfg.gy as f64);
        let m = self.particle_mass(cfg.rho);
        let p = &self.parts;
        let (mut k, mut u) = (0.0f64, 0.0f64);
        for i in 0..p.len {
            if p.active(i) && p.kind[i] == Kind::Fluid {
                k += ke2(p.u[i], p.v[i]);
                u -= gx * p.x[i] as f64 + gy * p.y[i] as f64;
            }
        }
        let (mut bk, mut bu) = (0.0f64, 0.0f64);
        for b in self.bodies.iter() {
            if let crate::rigid::Motion::Free { density } = b.spec.motion {
                let mp = self.particle_mass(density);
                let mass = mp * b.count as f64;
                let mut i2 = 0.0f64;
                if matches!(b.spec.shape, Shape::Rectangle) {
                    // The reference point is the centroid.
                    for q in 0..b.count {
                        let (qx, qy) = b.local(q, cfg.l0);
                        i2 += qx as f64 * qx as f64 + qy as f64 * qy as f64;
                    }
                    bk += 0.5 * mass * ke2(b.vx, b.vy)
                        + 0.5 * mp * i2 * (b.omega as f64 * b.omega as f64);
                    bu -= mass * (gx * b.cx as f64 + gy * b.cy as f64);
                } else {
                    // About the centroid (16), (17).
                    let (qgx, qgy) = b.centroid_local(cfg.l0);
                    let layout = b.layout();
                    for q in 0..b.count {
                        let (qx, qy) = layout.offset(q, cfg.l0);
                        let (dx, dy) = (qx as f64 - qgx, qy as f64 - qgy);
                        i2 += dx * dx + dy * dy;
                    }
                    let (px, py, vx, vy) = b.centroid_state(cfg.l0);
                    bk += 0.5 * mass * (vx * vx + vy * vy)
                        + 0.5 * mp * i2 * (b.omega as f64 * b.omega as f64);
                    bu -= mass * (gx * px + gy * py);
                }
            }
        }
        Energy {
            fluid_kinetic: 0.5 * m * k,
            fluid_potential: m * u,
            bodies_kinetic: bk,
            bodies_potential: bu,
            work: self.work_done,
        }
    }

    // ------------------------------------------------------------- diagnostics

    /// Number density (5) of particle `i` at the current positions, in any
    /// [`Scalar`] (e.g. [`crate::scalar::Fix`] for FPU-less targets), with
    /// radius `re_l0` (in `l0`). Call [`Solver::rebin`] first.
    pub fn number_density_in<S: Scalar>(&self, i: usize, re_l0: f32) -> Result<S, Error> {
        self.check_configured()?;
        if i >= self.parts.len || self.grid.cell_of(i) == NO_CELL {
            return Err(Error::InvalidParameter {
                name: Param::Particle,
                reason: "past the end or not binned",
            });
        }
        if !(re_l0 > 0.0 && re_l0 * self.cfg.l0 <= 2.0 * self.grid.cell_size()) {
            return Err(Error::InvalidParameter {
                name: Param::Re,
                reason: "must be in (0, 2 cell sizes]",
            });
        }
        let p = &self.parts;
        Ok(operators::number_density_in::<S, N>(
            &self.grid,
            &p.x,
            &p.y,
            i,
            self.cfg.l0,
            re_l0,
            |j| p.flags[j] & ACTIVE != 0,
        ))
    }

    /// Digests of the state, field by field.
    pub fn field_digests(&self) -> FieldDigests {
        let p = &self.parts;
        let n = p.len;
        let mut hf = Fnv64::new();
        for i in 0..n {
            hf.bytes(&[p.kind[i] as u8, p.body[i], p.flags[i] & (ACTIVE | SURFACE)]);
        }
        let f32s = |a: &[f32]| {
            let mut h = Fnv64::new();
            for v in &a[..n] {
                h.f32(*v);
            }
            h.finish()
        };
        let mut hb = Fnv64::new();
        hb.u32(self.steps);
        hb.f32(self.time);
        hb.u32(self.out_count);
        for b in self.bodies.iter() {
            for v in [b.cx, b.cy, b.angle, b.vx, b.vy, b.omega] {
                hb.f32(v);
            }
        }
        for g in self.gauges.iter() {
            hb.f32(g.max);
            hb.f32(g.t_max);
        }
        FieldDigests {
            flags: hf.finish(),
            x: f32s(&p.x),
            y: f32s(&p.y),
            u: f32s(&p.u),
            v: f32s(&p.v),
            p: f32s(&p.p),
            bodies: hb.finish(),
        }
    }

    /// One 64-bit digest of the whole state.
    pub fn digest(&self) -> u64 {
        self.field_digests().combined()
    }
}

/// Whether particle `i` is moved by the pressure: fluid, or a free body's.
#[inline(always)]
fn moves_freely<const N: usize>(p: &Particles<N>, bodies: &[Body], i: usize) -> bool {
    match p.kind[i] {
        Kind::Fluid => true,
        Kind::Rigid => bodies[p.body[i] as usize].is_free(),
        _ => false,
    }
}

/// Empty 45 deg sectors in a row that make a particle with `n* < beta n0`
/// a free-surface particle under [`SurfaceTest::Enclosure`]: two (a free
/// quarter-plane). A flat surface leaves three, a corner more; one alone
/// opens in the bulk of a deformed lattice (measured in the plate tank
/// while its square lattice settles), which is not a free surface.
const ENCLOSURE_GAP: u32 = 2;

/// Distance (in `l0`) at which a particle touches a body for
/// [`SurfaceTest::Enclosure`]: the first ring of the lattice (`l0` and
/// `sqrt 2 l0`). Until then the body's particles fill no sector, so that a
/// body encloses a fluid particle once it touches it, not across an air
/// gap. Measured (plate, 10 deg, 0-0.06 s, transducer Cp at -L): bodies
/// filling their sectors across the gap 108.6, eq. (19) alone 75.3
/// (reference 47.9): an enclosure across the gap loads the plate before
/// the water touches it.
const ENCLOSURE_TOUCH: f32 = 1.5;

/// The fraction of the distance left to the contact margin that a moving
/// body may cover in one step on its approach, beyond the body Courant
/// step (see [`Solver::time_step`]): the step falls by at most a fifth a
/// step, instead of by the whole ratio of the two limits at once.
const APPROACH: f32 = 0.2;

/// `|u|^2` in f64.
#[inline(always)]
fn ke2(u: f32, v: f32) -> f64 {
    let (u, v) = (u as f64, v as f64);
    u * u + v * v
}

/// The neighbour-distribution test of [`SurfaceTest::Distribution`]: whether
/// `|sum_j (r_j - r_i)|` over the included neighbours within `re` exceeds
/// `limit` in x or in y.
fn one_sided<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    re: f32,
    limit: f32,
    include: impl Fn(usize) -> bool,
) -> bool {
    let (mut sx, mut sy) = (0.0f32, 0.0f32);
    let mut any = false;
    grid.for_each_neighbour(x, y, i, re, |j, dx, dy, _| {
        if include(j) {
            sx += dx;
            sy += dy;
            any = true;
        }
    });
    !any || sx.abs() > limit || sy.abs() > limit
}
