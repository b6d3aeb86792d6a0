//! Physical and numerical parameters of a run, with their validation.

use crate::error::{Error, Param};

/// The rectangle covered by the neighbour grid, in metres. A fluid particle
/// that leaves it is dropped from the computation and counted.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Domain {
    /// Left edge (m).
    pub xmin: f32,
    /// Bottom edge (m).
    pub ymin: f32,
    /// Right edge (m).
    pub xmax: f32,
    /// Top edge (m).
    pub ymax: f32,
}

/// Which linear solver the pressure Poisson equation (9) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LinearSolverKind {
    /// Jacobi iteration.
    Jacobi,
    /// Conjugate gradients with a Jacobi (diagonal) preconditioner (default).
    Pcg,
    /// Conjugate gradients with a symmetric Gauss-Seidel preconditioner.
    PcgSgs,
    /// Conjugate gradients with the two-level preconditioner of
    /// `mps_core::coarse` (the diagonal plus a coarse correction on
    /// aggregates of grid cells). Needs spare matrix slots: not available
    /// in the matrix-free mode (`M = 0`).
    PcgCoarse,
}

/// Which form of the pressure gradient (4) the correction (10) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum GradientForm {
    /// Eq. (4) as printed: `(P_j - P_i)`.
    Printed,
    /// Koshizuka & Oka's stabilised form: `P_i` is replaced by the
    /// minimum pressure of `i` and its neighbours, which keeps every pair
    /// force repulsive and prevents particle clustering. Not antisymmetric:
    /// the pair terms of `i` and `j` differ, so momentum is not conserved.
    Stabilised,
    /// Pairwise-antisymmetric form `(P_i + P_j)`: the pair force on `j` is
    /// minus the one on `i` (momentum and angular momentum conserved), and
    /// the gradient is minus the adjoint of the velocity divergence
    /// `d/n0 sum (u_j - u_i).r_ij w / r^2`, which makes the projection
    /// energy-consistent (see [`crate::solver`]).
    Pairwise,
}

/// Source term of the pressure Poisson equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Source {
    /// Eq. (9) as printed: `-(gamma rho/dt^2)(n* - n0)/n0`.
    Density,
    /// Tanaka & Masunaga (2010): `(rho/dt) div u* - (gamma rho/dt^2)(n* - n0)/n0`.
    /// The divergence term makes the velocity field itself (not only the
    /// positions) incompressible, which removes most of the velocity noise of
    /// the density-only source; `gamma` then only stops the density drift.
    /// The compressibility enters as a rate, `alpha (P - P^n)/dt^2`.
    Mixed,
    /// Velocity divergence with a calibrated density term: the projection
    /// makes `<div u^{n+1}> = gamma (n* - n0) / (kappa n0 dt)`, where
    /// `kappa` is the number density's response to a volumetric strain on
    /// the initial lattice ([`crate::kernel::Lattice::strain`]; 1.417 at
    /// `re = 2.1 l0`), so that `gamma` is the fraction of the density error
    /// removed per step whatever the radius. The divergence is the
    /// difference form `d/n0 sum (u_j - u_i).r_ij w / r^2` over the same
    /// neighbours as the gradient. Compressibility as a rate, as for
    /// [`Source::Mixed`].
    Divergence,
}

/// The operator of the pressure equation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PpeOperator {
    /// The Laplacian model (6) at `re_lap` (the paper's).
    Laplacian,
    /// The discrete projection `(1 - blend) D M^-1 D^T + blend L`: `D` the
    /// divergence of [`Source::Divergence`], `D^T` (minus) the pairwise
    /// gradient, `M` the particle densities, `L` the Laplacian (6). With
    /// `blend = 0` the pressure makes the corrected velocity exactly
    /// divergence-free in the discrete sense used by the source; `L` fills
    /// in the pressure modes that `D^T` does not see (the checkerboard).
    /// For `blend <= 1/2` and the pairwise gradient the correction can only
    /// remove kinetic energy (see `mps_core::ppe::Projection`).
    Projection {
        /// Weight of the Laplacian, in `[0, 1]`.
        blend: f32,
    },
}

/// How free-surface particles are found (they get `P = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SurfaceTest {
    /// Eq. (19): `n* < beta n0`.
    NumberDensity,
    /// Eq. (19), confirmed by the neighbour-distribution test (as in
    /// MPS-Basic): a particle with `n* < beta n0` is on the surface only if
    /// `|sum_j (r_j - r_i)|` over its neighbours within the small radius
    /// exceeds `threshold l0` in x or y, i.e. its neighbours sit on one side.
    /// Particles inside a dense crowd that happen to have a low `n*` stay
    /// unknowns, which removes most surface flicker in still water.
    Distribution {
        /// Threshold in `l0` (MPS-Basic uses 0.2).
        threshold: f32,
    },
    /// Eq. (19), confirmed by an empty direction: a particle with
    /// `n* < beta n0` is on the surface only if two neighbouring ones of the
    /// eight 45 deg sectors around it (a quarter-plane) hold no active
    /// particle within the small radius (`operators::sectors`,
    /// `operators::widest_gap`; walls, dummies and bodies count, so
    /// a particle against a wall or a body is not on a free surface). The
    /// free region ahead of a surface particle is the idea of the
    /// scan-region test of Marrone et al. (2010, "Fast free-surface
    /// detection and level-set function definition in SPH solvers", J.
    /// Comput. Phys. 229), here on the 8 directions of the neighbour lattice.
    /// A particle beside a void of one or two particles in the bulk (which
    /// the settling square lattice opens, deep under the surface) has a low
    /// `n*` but no free quarter-plane, so it stays an unknown instead of a
    /// Dirichlet hole `P = 0`.
    Enclosure,
}

/// Particle collision model (as most MPS codes have; off in the paper's
/// printed method): a pair closer than `distance` that still approaches has
/// its normal relative velocity reversed with restitution `restitution`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Collision {
    /// Collision distance in units of `l0` (default 0.5).
    pub distance: f32,
    /// Restitution coefficient in `[0, 1]` (default 0.2).
    pub restitution: f32,
}

/// Particle shifting (Lind et al. 2012, in the Fickian form of Skillen et
/// al. 2013 with the MPS number density as the concentration): after the
/// correction (12) each fluid particle moves by
/// `dr_i = -coefficient l0^2 (grad n)_i / n0`, away from crowded
/// neighbours, with `(grad n)_i = sum_j (re/r^3)(r_j - r_i)` the gradient of
/// (5). Free-surface particles and their neighbours within the small radius
/// move only along the surface (the component along `grad n` is removed),
/// so the surface is not pushed out. Velocities are not changed: shifting
/// does no work on the kinetic energy (its potential-energy change is
/// booked in [`crate::energy::Work::shifting`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Shifting {
    /// Dimensionless coefficient (a fraction of `l0^2` per step).
    pub coefficient: f32,
}

/// All parameters of a run.
///
/// `Default` is the project's scheme: the paper's radii (2.1/4.0 `l0`), no
/// viscosity, no collision model, and an energy-consistent projection in
/// place of the printed PPE (9): the pairwise-antisymmetric gradient, the
/// divergence source with a relaxed density term and the blended discrete
/// projection operator (see [`PpeOperator::Projection`] and
/// `mps_core::ppe::Projection`). [`Config::printed`] is eq. (9)-(10) as the
/// paper prints them; [`Config::legacy`] the stabilised scheme of the
/// project's first releases.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Config {
    /// Initial particle spacing `l0` (m).
    pub l0: f32,
    /// Kernel radius for number density, gradient, viscosity and surface
    /// detection, in `l0` (paper: 2.1).
    pub re_small: f32,
    /// Kernel radius for the PPE Laplacian, in `l0` (paper: 4.0).
    pub re_lap: f32,
    /// Free-surface threshold `beta` of eq. (19), in (0, 1) (default 0.97).
    pub beta: f32,
    /// Courant number `C` of eq. (20) (default 0.2).
    pub courant: f32,
    /// Upper bound of the time step (s).
    pub dt_max: f32,
    /// Water density (kg/m^3), also the density of wall particles in the PPE.
    pub rho: f32,
    /// Gravity, x component (m/s^2).
    pub gx: f32,
    /// Gravity, y component (m/s^2).
    pub gy: f32,
    /// Kinematic viscosity (m^2/s); 0 in the paper.
    pub nu: f32,
    /// Gradient form of the correction (10).
    pub gradient: GradientForm,
    /// Clamp negative pressures to 0 after each solve (default true).
    pub clamp_negative: bool,
    /// Linear solver of the PPE.
    pub solver: LinearSolverKind,
    /// Relative-residual tolerance of the PPE solve (`||b - Ax|| / ||b||`).
    pub tolerance: f32,
    /// Iteration cap of the PPE solve.
    pub max_iterations: u32,
    /// Return [`Error::SolverNotConverged`] instead of only flagging it.
    pub require_convergence: bool,
    /// PPE source term (default [`Source::Density`], the paper's; see the crate README).
    pub source: Source,
    /// Relaxation coefficient `gamma` of the PPE source: the right-hand side
    /// of (9) is multiplied by it (default 0.2; the paper prints 1, which
    /// makes still water ring). See the crate README.
    pub relaxation: f32,
    /// Artificial compressibility `alpha` (1/Pa): adds `-(alpha rho/dt^2) P`
    /// to the left of (9), which makes the matrix strictly diagonally dominant
    /// (default 4.5e-10; 0 gives the printed equation).
    pub compressibility: f32,
    /// Collision model, `None` to disable.
    pub collision: Option<Collision>,
    /// Free-surface test (default: eq. (19) alone).
    pub surface: SurfaceTest,
    /// Operator of the pressure equation.
    pub operator: PpeOperator,
    /// Whether wall particles can be free-surface particles (eq. (19)
    /// applied to them, as in the paper). With `false` every wall particle
    /// is a PPE unknown, which a tank built of wall layers only (no
    /// dummies) needs: its outer layers have a low number density.
    pub wall_surface: bool,
    /// Courant number of the bodies' own speed, 0 for `courant`: `dt <=
    /// body_courant l0 / max |u_body|` while a moving body is within the
    /// Laplacian radius (plus a step's travel) of the fluid. A body particle meets a fluid
    /// particle over one spacing; the contact (and with it the impact
    /// impulse) is resolved only if the body advances a small fraction of
    /// a spacing per step.
    pub body_courant: f32,
    /// Courant number of the contact point (issue 26), 0 for none. While a
    /// moving body is wetting ([`crate::contact::Wetting`]: its wetted span
    /// grows along it and has not reached both ends), `dt <=
    /// contact_courant l0 / max(u_contact, |u_body|)`, with `u_contact` the
    /// span's measured speed (`body_courant` until it is known). Once the
    /// body is wetted over its length there is no contact point, and
    /// `body_courant` no longer applies: the step grows back by at most
    /// 20 % a step to what (20) and the other limits allow.
    pub contact_courant: f32,
    /// Relaxation time of the density term of [`Source::Divergence`] (s):
    /// the projection targets `<div u^{n+1}> = (n* - n0) / (kappa n0
    /// density_time)`, so a density error decays as `exp(-t/density_time)`
    /// whatever the step, and the pressure it takes is `O(rho l0^2 e /
    /// (density_time dt))`, whose velocity does not grow as `dt` shrinks.
    /// 0: the per-step form with `relaxation` (`gamma/dt`).
    pub density_time: f32,
    /// Particle shifting, `None` to disable (the paper has none).
    pub shifting: Option<Shifting>,
    /// The neighbour-grid domain.
    pub domain: Domain,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            l0: 0.01,
            re_small: 2.1,
            re_lap: 4.0,
            beta: 0.97,
            courant: 0.2,
            dt_max: 1.0e-3,
            rho: 1000.0,
            gx: 0.0,
            gy: -9.81,
            nu: 0.0,
            gradient: GradientForm::Pairwise,
            clamp_negative: true,
            solver: LinearSolverKind::Pcg,
            tolerance: 1.0e-5,
            max_iterations: 2000,
            require_convergence: false,
            source: Source::Divergence,
            relaxation: 0.05,
            compressibility: 4.5e-10,
            collision: None,
            surface: SurfaceTest::NumberDensity,
            operator: PpeOperator::Projection { blend: 0.5 },
            wall_surface: false,
            body_courant: 0.05,
            contact_courant: 0.0,
            density_time: DENSITY_TIME,
            shifting: None,
            domain: Domain {
                xmin: -1.0,
                ymin: -1.0,
                xmax: 1.0,
                ymax: 1.0,
            },
        }
    }
}

/// Default relaxation time of the density term (s), see [`Config::density_time`].
const DENSITY_TIME: f32 = 0.01;

impl Config {
    /// Eqs. (4), (9), (10) as the paper prints them: the gradient with
    /// `(P_j - P_i)`, the density source with relaxation 1, no
    /// compressibility, the Laplacian operator (6), wall particles subject
    /// to the surface test (19), no collision model. Unstable at the
    /// paper's radii (see the README's formulation section); kept to
    /// measure it.
    pub fn printed() -> Config {
        Config {
            gradient: GradientForm::Printed,
            source: Source::Density,
            relaxation: 1.0,
            compressibility: 0.0,
            operator: PpeOperator::Laplacian,
            wall_surface: true,
            body_courant: 0.0,
            contact_courant: 0.0,
            density_time: 0.0,
            ..Config::default()
        }
    }

    /// The stabilised scheme of the project's first releases: the
    /// minimum-pressure gradient, the density source relaxed by 0.2 with
    /// artificial compressibility 4.5e-10 /Pa, the Laplacian operator and
    /// the collision model (distance 0.5 `l0`, restitution 0.2). It creates
    /// energy at impact (see the README).
    pub fn legacy() -> Config {
        Config {
            gradient: GradientForm::Stabilised,
            relaxation: 0.2,
            collision: Some(Collision {
                distance: 0.5,
                restitution: 0.2,
            }),
            ..Config::printed()
        }
        .with_compressibility(4.5e-10)
    }

    fn with_compressibility(mut self, alpha: f32) -> Config {
        self.compressibility = alpha;
        self
    }
}

fn bad(name: Param, reason: &'static str) -> Error {
    Error::InvalidParameter { name, reason }
}

fn positive(v: f32, name: Param) -> Result<(), Error> {
    if !v.is_finite() {
        return Err(bad(name, "must be finite"));
    }
    if !(v > 0.0) {
        return Err(bad(name, "must be > 0"));
    }
    Ok(())
}

impl Config {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        positive(self.l0, Param::L0)?;
        if !(self.re_small.is_finite() && self.re_small > 1.0 && self.re_small <= 64.0) {
            return Err(bad(Param::ReSmall, "must be in (1, 64] l0"));
        }
        if !(self.re_lap.is_finite() && self.re_lap > 1.0 && self.re_lap <= 64.0) {
            return Err(bad(Param::ReLap, "must be in (1, 64] l0"));
        }
        if !(self.beta > 0.0 && self.beta < 1.0) {
            return Err(bad(Param::Beta, "must be in (0, 1)"));
        }
        positive(self.courant, Param::Courant)?;
        if self.courant > 1.0 {
            return Err(bad(Param::Courant, "must be <= 1"));
        }
        positive(self.dt_max, Param::DtMax)?;
        positive(self.rho, Param::Rho)?;
        if !self.gx.is_finite() {
            return Err(bad(Param::Gx, "must be finite"));
        }
        if !self.gy.is_finite() {
            return Err(bad(Param::Gy, "must be finite"));
        }
        if !(self.nu.is_finite() && self.nu >= 0.0) {
            return Err(bad(Param::Nu, "must be finite and >= 0"));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(bad(Param::Tolerance, "must be in (0, 1)"));
        }
        if self.max_iterations == 0 {
            return Err(bad(Param::MaxIterations, "must be >= 1"));
        }
        if !(self.relaxation.is_finite() && self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(bad(Param::Relaxation, "must be in (0, 1]"));
        }
        if !(self.compressibility.is_finite() && self.compressibility >= 0.0) {
            return Err(bad(Param::Compressibility, "must be finite and >= 0"));
        }
        if let Some(c) = self.collision {
            if !(c.distance.is_finite() && c.distance > 0.0 && c.distance < 1.0) {
                return Err(bad(Param::CollisionDistance, "must be in (0, 1) l0"));
            }
            if !(c.restitution >= 0.0 && c.restitution <= 1.0) {
                return Err(bad(Param::CollisionRestitution, "must be in [0, 1]"));
            }
        }
        if let SurfaceTest::Distribution { threshold } = self.surface {
            if !(threshold.is_finite() && threshold > 0.0) {
                return Err(bad(Param::SurfaceThreshold, "must be > 0 l0"));
            }
        }
        if !(self.body_courant.is_finite() && self.body_courant >= 0.0 && self.body_courant <= 1.0)
        {
            return Err(bad(Param::BodyCourant, "must be in [0, 1]"));
        }
        if !(self.contact_courant.is_finite()
            && self.contact_courant >= 0.0
            && self.contact_courant <= 1.0)
        {
            return Err(bad(Param::ContactCourant, "must be in [0, 1]"));
        }
        if !(self.density_time.is_finite() && self.density_time >= 0.0) {
            return Err(bad(Param::DensityTime, "must be finite and >= 0"));
        }
        if let Some(sh) = self.shifting {
            if !(sh.coefficient.is_finite() && sh.coefficient > 0.0 && sh.coefficient <= 0.5) {
                return Err(bad(Param::ShiftingCoefficient, "must be in (0, 0.5]"));
            }
        }
        if let PpeOperator::Projection { blend } = self.operator {
            if !(0.0..=1.0).contains(&blend) {
                return Err(bad(Param::OperatorBlend, "must be in [0, 1]"));
            }
            if self.solver == LinearSolverKind::PcgSgs {
                return Err(bad(
                    Param::Solver,
                    "the projection operator has no Gauss-Seidel sweep: use pcg or jacobi",
                ));
            }
        }
        let d = &self.domain;
        for (v, name) in [
            (d.xmin, Param::DomainXmin),
            (d.ymin, Param::DomainYmin),
            (d.xmax, Param::DomainXmax),
            (d.ymax, Param::DomainYmax),
        ] {
            if !v.is_finite() {
                return Err(bad(name, "must be finite"));
            }
        }
        if !(d.xmax > d.xmin) {
            return Err(bad(Param::DomainXmax, "must be > domain.xmin"));
        }
        if !(d.ymax > d.ymin) {
            return Err(bad(Param::DomainYmax, "must be > domain.ymin"));
        }
        Ok(())
    }
}
