//! The choices of a run's scheme (solver, gradient, source, operator,
//! surface test, collision, shifting) and the grid domain.

use super::check::key;
use crate::error::{require, Error, Param};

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

impl Domain {
    pub(super) fn check(&self) -> Result<(), Error> {
        for (v, name) in [
            (self.xmin, Param::DomainXmin),
            (self.ymin, Param::DomainYmin),
            (self.xmax, Param::DomainXmax),
            (self.ymax, Param::DomainYmax),
        ] {
            require(v.is_finite(), name, "must be finite")?;
        }
        require(
            self.xmax > self.xmin,
            Param::DomainXmax,
            "must be > domain.xmin",
        )?;
        require(
            self.ymax > self.ymin,
            Param::DomainYmax,
            "must be > domain.ymin",
        )
    }
}

/// Which linear solver the pressure Poisson equation (9) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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

/// Source term of the pressure Poisson equation, with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Source {
    /// Eq. (9) as printed: `-(gamma rho/dt^2)(n* - n0)/n0`.
    Density {
        /// Relaxation `gamma`: the right-hand side of (9) is multiplied by
        /// it (the paper prints 1, which makes still water ring), in `(0, 1]`.
        relaxation: f32,
    },
    /// Tanaka & Masunaga (2010): `(rho/dt) div u* - (gamma rho/dt^2)(n* - n0)/n0`.
    /// The divergence term makes the velocity field itself (not only the
    /// positions) incompressible, which removes most of the velocity noise of
    /// the density-only source; `gamma` then only stops the density drift.
    /// The compressibility enters as a rate, `alpha (P - P^n)/dt^2`.
    Mixed {
        /// Relaxation `gamma` of the density term, in `(0, 1]`.
        relaxation: f32,
    },
    /// Velocity divergence with a calibrated density term: the projection
    /// makes `<div u^{n+1}> = gamma (n* - n0) / (kappa n0 dt)`, where
    /// `kappa` is the number density's response to a volumetric strain on
    /// the initial lattice ([`crate::kernel::Lattice::strain`]; 1.417 at
    /// `re = 2.1 l0`), so that `gamma` is the fraction of the density error
    /// removed per step whatever the radius. The divergence is the
    /// difference form `d/n0 sum (u_j - u_i).r_ij w / r^2` over the same
    /// neighbours as the gradient. Compressibility as a rate, as for
    /// [`Source::Mixed`].
    Divergence {
        /// Relaxation `gamma` of the density term, in `(0, 1]`; unused
        /// when `density_time > 0`.
        relaxation: f32,
        /// Relaxation time of the density term (s): the projection targets
        /// `<div u^{n+1}> = (n* - n0) / (kappa n0 density_time)`, so a
        /// density error decays as `exp(-t/density_time)` whatever the step,
        /// and the pressure it takes is `O(rho l0^2 e / (density_time dt))`,
        /// whose velocity does not grow as `dt` shrinks. 0: the per-step
        /// form with `relaxation` (`gamma/dt`).
        #[cfg_attr(feature = "serde", serde(rename = "density_time_s"))]
        density_time: f32,
    },
}

impl Source {
    /// The relaxation `gamma` of the density term.
    pub const fn relaxation(&self) -> f32 {
        match *self {
            Source::Density { relaxation }
            | Source::Mixed { relaxation }
            | Source::Divergence { relaxation, .. } => relaxation,
        }
    }

    /// Sets the relaxation `gamma` of whichever form this is.
    pub fn set_relaxation(&mut self, gamma: f32) {
        match self {
            Source::Density { relaxation }
            | Source::Mixed { relaxation }
            | Source::Divergence { relaxation, .. } => *relaxation = gamma,
        }
    }

    /// Sets the relaxation time of [`Source::Divergence`] (s); the other
    /// forms have none and are left as they are.
    pub fn set_density_time(&mut self, t: f32) {
        if let Source::Divergence { density_time, .. } = self {
            *density_time = t;
        }
    }

    /// The relaxation time of [`Source::Divergence`]'s density term (s), 0
    /// for the other forms (which relax per step).
    pub const fn density_time(&self) -> f32 {
        match *self {
            Source::Divergence { density_time, .. } => density_time,
            _ => 0.0,
        }
    }
}

/// The operator of the pressure equation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
        #[cfg_attr(feature = "serde", serde(rename = "threshold_l0"))]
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
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Collision {
    /// Collision distance in units of `l0` (default 0.5).
    #[cfg_attr(feature = "serde", serde(rename = "distance_l0"))]
    pub distance: f32,
    /// Restitution coefficient in `[0, 1]` (default 0.2).
    pub restitution: f32,
}

impl Collision {
    pub(super) fn check(&self) -> Result<(), Error> {
        let k = key("collision");
        let d = self.distance;
        require(
            d.is_finite() && d > 0.0 && d < 1.0,
            k("distance_l0"),
            "must be in (0, 1) l0",
        )?;
        require(
            self.restitution >= 0.0 && self.restitution <= 1.0,
            k("restitution"),
            "must be in [0, 1]",
        )
    }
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
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Shifting {
    /// Dimensionless coefficient (a fraction of `l0^2` per step).
    pub coefficient: f32,
}

impl Shifting {
    pub(super) fn check(&self) -> Result<(), Error> {
        let c = self.coefficient;
        require(
            c.is_finite() && c > 0.0 && c <= 0.5,
            key("shifting")("coefficient"),
            "must be in (0, 0.5]",
        )
    }
}
