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
//! # Files
//! This file holds the world and the step as a list of phases. The phases
//! live beside it: `time_step.rs` (1, with the bodies' limits and the
//! wetting), `forces/` (viscosity, collision, shifting: a file each behind
//! one `Explicit` interface), `pressure.rs`
//! (4-6: density, surface, the PPE and the correction), `setup.rs` (the
//! builders), `access.rs` (reading the state, the setters, rebinning),
//! `scratch.rs` (the PPE work vectors by name outside the solve) and
//! `diagnostics.rs` (energy budget, digests).
//!
//! # Other densities than water's
//! Eq. (9) is used divided by the density, `<div (1/rho) grad P> =
//! -(gamma/dt^2)(n* - n0)/n0`, with the pair density `(rho_i + rho_j)/2` in
//! the Laplacian, and the particle's own density in the correction (10).
//! For water alone this is exactly (9). A free body uses its own density;
//! walls and forced bodies use the water's.

use crate::capacity::{MAX_BODIES, MAX_GAUGES};
use crate::coarse;
use crate::config::{Config, GradientForm, SurfaceTest};
use crate::digest::{FieldDigests, Fnv64};
use crate::energy::{self, Energy};
use crate::error::{fits, non_negative, require, Error, Field, Param};
use crate::gauge::{Gauge, Sensor, GAUGE_PARTICLES, GAUGE_RADIUS, NO_PARTICLE, TRACTION_BEHIND};
use crate::grid::{Grid, NO_CELL};
use crate::kernel::Lattice;
use crate::math::{maxf, sqrtf};
use crate::operators;
use crate::particles::{Kind, Particles, ACTIVE, CLAMPED, ENCLOSED, SURFACE, UNKNOWN};
use crate::ppe::{self, Csr, Work};
use crate::rigid::{Body, BodySpec, Motion, Shape};
use crate::scalar::Scalar;

mod access;
mod diagnostics;
mod forces;
use forces::{Explicit, Viscosity};
mod pressure;
mod scratch;
mod setup;
mod time_step;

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
    /// ([`Pressure::clamp_negative`](crate::config::Pressure::clamp_negative)).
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
    /// The configuration here is a placeholder of zero bits (a `static`
    /// solver stays in `.bss`);
    /// [`Solver::reset`] must install a real one
    /// before any use; until then the fallible calls return
    /// [`Error::NotConfigured`].
    pub const fn new() -> Self {
        // A capacity the u16 indices cannot address fails to compile.
        #[allow(clippy::let_unit_value)]
        let () = Self::FITS_U16;
        Solver {
            cfg: Config::ZEROED,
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
        let kernel = crate::config::check::key("kernel");
        let lattice = |re: f32, key: &'static str| {
            Lattice::new(re).ok_or(Error::InvalidParameter {
                name: kernel(key),
                reason: "must be in (1, 64] l0",
            })
        };
        let small = lattice(cfg.kernel.re_small, "re_small_l0")?;
        let lap = lattice(cfg.kernel.re_lap, "re_lap_l0")?;
        // Cells cover the small radius in one cell and the Laplacian radius in
        // two; a hair above, so that rounding in the cell coordinates can
        // never separate two neighbours by one cell more.
        let mut rmax = maxf(cfg.kernel.re_small, 0.5 * cfg.kernel.re_lap);
        if let Some(c) = cfg.collision {
            rmax = maxf(rmax, c.distance);
        }
        let h = rmax * cfg.kernel.l0 * 1.001;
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

    /// Particle capacity `N`.
    pub const fn capacity(&self) -> usize {
        N
    }
    /// Matrix-entry capacity `M`.
    pub const fn entry_capacity(&self) -> usize {
        M
    }

    /// The densities of the PPE and the correction ([`ppe::Densities`]).
    fn densities(&self) -> ppe::Densities {
        let mut body = [self.cfg.physics.rho; MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            body[k] = b.density(self.cfg.physics.rho);
        }
        ppe::Densities {
            rho: self.cfg.physics.rho,
            body,
        }
    }

    #[inline(always)]
    fn moves_freely(&self, i: usize) -> bool {
        moves_freely(&self.parts, &self.bodies, i)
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
        if !rep.converged && self.cfg.linear_solver.require_convergence {
            return Err(Error::SolverNotConverged {
                step: self.steps + 1,
                iterations: rep.iterations,
                residual: rep.residual,
            });
        }
        // Correction (10)-(12), then particle shifting.
        self.correct(dt);
        if let Some(sh) = self.cfg.shifting {
            sh.apply(self, dt)?;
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
        if self.cfg.time.contact_courant > 0.0 {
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

    /// Phase 2, the explicit part (8): viscosity and gravity give `u*`, then
    /// `r* = r + dt u*`; forced bodies move at their prescribed velocity.
    fn predict(&mut self, dt: f32) -> Result<(), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        if cfg.physics.nu > 0.0 {
            Viscosity { nu: cfg.physics.nu }.apply(self, dt)?;
        }
        for i in 0..len {
            if !self.parts.active(i) || !self.moves_freely(i) {
                continue;
            }
            let p = &mut self.parts;
            p.u[i] += dt * cfg.physics.gx;
            p.v[i] += dt * cfg.physics.gy;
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
        self.rebin()?;
        if let Some(c) = self.cfg.collision {
            c.apply(self, dt)?;
        }
        Ok(())
    }

    /// Phase 7, the bodies: free ones made rigid again (13)-(18), forced
    /// ones moved along their velocity.
    fn restore_bodies(&mut self, dt: f32) {
        let l0 = self.cfg.kernel.l0;
        for b in 0..self.bodies.len() {
            let p = &mut self.parts;
            let body = &mut self.bodies[b];
            if body.is_free() {
                body.project(l0, dt, &mut p.kinematics());
            } else {
                body.advance_forced(l0, dt, &mut p.kinematics());
            }
        }
    }

    /// The work of gravity on the fluid over the step, with the final
    /// velocities (see [`crate::energy`]).
    fn gravity_work(&mut self, dt: f32) {
        let cfg = self.cfg;
        let len = self.parts.len;
        let m = self.particle_mass(cfg.physics.rho);
        let mut wg = 0.0f64;
        for i in 0..len {
            let p = &self.parts;
            if p.active(i) && p.kind[i] == Kind::Fluid {
                wg += (cfg.physics.gx * p.u[i] + cfg.physics.gy * p.v[i]) as f64;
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

/// `|u|^2` in f64.
#[inline(always)]
fn ke2(u: f32, v: f32) -> f64 {
    let (u, v) = (u as f64, v as f64);
    u * u + v * v
}
