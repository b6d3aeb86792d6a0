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
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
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
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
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
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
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
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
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
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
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

/// The kernel of the particle interactions: the spacing and the radii.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Kernel {
    /// Initial particle spacing `l0` (m).
    #[cfg_attr(feature = "serde", serde(rename = "l0_m"))]
    pub l0: f32,
    /// Kernel radius for number density, gradient, viscosity and surface
    /// detection, in `l0` (paper: 2.1).
    #[cfg_attr(feature = "serde", serde(rename = "re_small_l0"))]
    pub re_small: f32,
    /// Kernel radius for the PPE Laplacian, in `l0` (paper: 4.0).
    #[cfg_attr(feature = "serde", serde(rename = "re_lap_l0"))]
    pub re_lap: f32,
}

/// The time step: eq. (20) and the limits that resolve a moving body's contact.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct TimeStep {
    /// Courant number `C` of eq. (20) (default 0.2).
    pub courant: f32,
    /// Upper bound of the time step (s).
    #[cfg_attr(feature = "serde", serde(rename = "dt_max_s"))]
    pub dt_max: f32,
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
    /// Largest relative change of the step from one step to the next
    /// while a moving body approaches the fluid or wets (default 0.2): a
    /// sudden cut of `dt` scales the divergence source (`1/dt`) at once,
    /// which can pull a whole tank negative for a step; in `(0, 1]`.
    pub step_change: f32,
}

/// The fluid's physical constants.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Physics {
    /// Water density (kg/m^3), also the density of wall particles in the PPE.
    #[cfg_attr(feature = "serde", serde(rename = "water_density_kg_m3"))]
    pub rho: f32,
    /// Gravity, x component (m/s^2).
    #[cfg_attr(feature = "serde", serde(rename = "gravity_x_m_s2"))]
    pub gx: f32,
    /// Gravity, y component (m/s^2).
    #[cfg_attr(feature = "serde", serde(rename = "gravity_y_m_s2"))]
    pub gy: f32,
    /// Kinematic viscosity (m^2/s); 0 in the paper.
    #[cfg_attr(feature = "serde", serde(rename = "viscosity_m2_s"))]
    pub nu: f32,
}

/// How the free surface is found (its particles get `P = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Surface {
    /// The test (default: eq. (19) alone).
    pub test: SurfaceTest,
    /// Free-surface threshold `beta` of eq. (19), in (0, 1) (default 0.97).
    pub beta: f32,
    /// Whether wall particles can be free-surface particles (eq. (19)
    /// applied to them, as in the paper). With `false` every wall particle
    /// is a PPE unknown, which a tank built of wall layers only (no
    /// dummies) needs: its outer layers have a low number density.
    pub wall_surface: bool,
}

/// The pressure equation (9) and the correction (10).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Pressure {
    /// Gradient form of the correction (10).
    pub gradient: GradientForm,
    /// Source term, with its parameters (default [`Source::Divergence`],
    /// relaxation 0.05, relaxation time 0.01 s).
    pub source: Source,
    /// Operator of the pressure equation.
    pub operator: PpeOperator,
    /// Artificial compressibility `alpha` (1/Pa): adds `-(alpha rho/dt^2) P`
    /// to the left of (9), which makes the matrix strictly diagonally dominant
    /// (default 4.5e-10; 0 gives the printed equation).
    #[cfg_attr(feature = "serde", serde(rename = "compressibility_per_pa"))]
    pub compressibility: f32,
    /// Clamp negative pressures to 0 after each solve (default true).
    #[cfg_attr(feature = "serde", serde(rename = "clamp_negative_pressure"))]
    pub clamp_negative: bool,
}

/// The linear solver of the pressure equation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct LinearSolver {
    /// Which solver.
    pub kind: LinearSolverKind,
    /// Relative-residual tolerance of the solve (`||b - Ax|| / ||b||`).
    pub tolerance: f32,
    /// Iteration cap of the solve.
    pub max_iterations: u32,
    /// Return [`Error::SolverNotConverged`] instead of only flagging it.
    pub require_convergence: bool,
}

/// All parameters of a run, in the groups of a case file.
///
/// `Default` is the project's scheme: the paper's radii (2.1/4.0 `l0`), no
/// viscosity, no collision model, and an energy-consistent projection in
/// place of the printed PPE (9): the pairwise-antisymmetric gradient, the
/// divergence source with a relaxed density term and the blended discrete
/// projection operator (see [`PpeOperator::Projection`] and
/// `mps_core::ppe::Projection`). [`Config::printed`] is eq. (9)-(10) as the
/// paper prints them; [`Config::legacy`] the stabilised scheme of the
/// project's first releases.
///
/// ```
/// use mps_core::config::{Config, SurfaceTest};
/// let mut cfg = Config::default();
/// cfg.kernel.l0 = 0.001;
/// cfg.surface.test = SurfaceTest::Enclosure;
/// assert!(cfg.validate().is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct Config {
    /// Spacing and radii.
    pub kernel: Kernel,
    /// The time step.
    pub time: TimeStep,
    /// Density, gravity, viscosity.
    pub physics: Physics,
    /// The free-surface test.
    pub surface: Surface,
    /// The pressure equation and the correction.
    pub pressure: Pressure,
    /// The linear solver of the pressure equation.
    pub linear_solver: LinearSolver,
    /// Collision model, `None` to disable.
    pub collision: Option<Collision>,
    /// Particle shifting, `None` to disable (the paper has none).
    pub shifting: Option<Shifting>,
    /// The neighbour-grid domain.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub domain: Domain,
}

impl Config {
    /// [`Config::default`], as a constant.
    pub const DEFAULT: Config = Config {
        kernel: Kernel {
            l0: 0.01,
            re_small: 2.1,
            re_lap: 4.0,
        },
        time: TimeStep {
            courant: 0.2,
            dt_max: 1.0e-3,
            body_courant: 0.05,
            contact_courant: 0.0,
            step_change: 0.2,
        },
        physics: Physics {
            rho: 1000.0,
            gx: 0.0,
            gy: -9.81,
            nu: 0.0,
        },
        surface: Surface {
            test: SurfaceTest::NumberDensity,
            beta: 0.97,
            wall_surface: false,
        },
        pressure: Pressure {
            gradient: GradientForm::Pairwise,
            source: Source::Divergence {
                relaxation: 0.05,
                density_time: 0.01,
            },
            operator: PpeOperator::Projection { blend: 0.5 },
            compressibility: 4.5e-10,
            clamp_negative: true,
        },
        linear_solver: LinearSolver {
            kind: LinearSolverKind::Pcg,
            tolerance: 1.0e-5,
            max_iterations: 2000,
            require_convergence: false,
        },
        collision: None,
        shifting: None,
        domain: Domain {
            xmin: -1.0,
            ymin: -1.0,
            xmax: 1.0,
            ymax: 1.0,
        },
    };
}

impl Config {
    /// Every number 0, every enum at its first variant, every option off:
    /// all zero bits, so that a `static` [`crate::Solver`] (which holds its
    /// configuration) sits in `.bss`, not in flash. Not a valid
    /// configuration: the solver's placeholder until it is configured.
    pub(crate) const ZEROED: Config = Config {
        kernel: Kernel {
            l0: 0.0,
            re_small: 0.0,
            re_lap: 0.0,
        },
        time: TimeStep {
            courant: 0.0,
            dt_max: 0.0,
            body_courant: 0.0,
            contact_courant: 0.0,
            step_change: 0.0,
        },
        physics: Physics {
            rho: 0.0,
            gx: 0.0,
            gy: 0.0,
            nu: 0.0,
        },
        surface: Surface {
            test: SurfaceTest::NumberDensity,
            beta: 0.0,
            wall_surface: false,
        },
        pressure: Pressure {
            gradient: GradientForm::Printed,
            source: Source::Density { relaxation: 0.0 },
            operator: PpeOperator::Laplacian,
            compressibility: 0.0,
            clamp_negative: false,
        },
        linear_solver: LinearSolver {
            kind: LinearSolverKind::Jacobi,
            tolerance: 0.0,
            max_iterations: 0,
            require_convergence: false,
        },
        collision: None,
        shifting: None,
        domain: Domain {
            xmin: 0.0,
            ymin: 0.0,
            xmax: 0.0,
            ymax: 0.0,
        },
    };
}

impl Default for Config {
    fn default() -> Config {
        Config::DEFAULT
    }
}

/// Each group's default is its part of [`Config::DEFAULT`] (what a case
/// file's left-out keys take).
macro_rules! group_defaults {
    ($($group:ident: $ty:ty),*) => {
        $(impl Default for $ty {
            fn default() -> $ty {
                Config::DEFAULT.$group
            }
        })*
    };
}

group_defaults!(
    kernel: Kernel,
    time: TimeStep,
    physics: Physics,
    surface: Surface,
    pressure: Pressure,
    linear_solver: LinearSolver
);

impl Config {
    /// Eqs. (4), (9), (10) as the paper prints them: the gradient with
    /// `(P_j - P_i)`, the density source with relaxation 1, no
    /// compressibility, the Laplacian operator (6), wall particles subject
    /// to the surface test (19), no collision model. Unstable at the
    /// paper's radii (see the README's formulation section); kept to
    /// measure it.
    pub fn printed() -> Config {
        let mut c = Config::default();
        c.pressure = Pressure {
            gradient: GradientForm::Printed,
            source: Source::Density { relaxation: 1.0 },
            operator: PpeOperator::Laplacian,
            compressibility: 0.0,
            ..c.pressure
        };
        c.surface.wall_surface = true;
        c.time.body_courant = 0.0;
        c.time.contact_courant = 0.0;
        c
    }

    /// The stabilised scheme of the project's first releases: the
    /// minimum-pressure gradient, the density source relaxed by 0.2 with
    /// artificial compressibility 4.5e-10 /Pa, the Laplacian operator and
    /// the collision model (distance 0.5 `l0`, restitution 0.2). It creates
    /// energy at impact (see the README).
    pub fn legacy() -> Config {
        let mut c = Config::printed();
        c.pressure.gradient = GradientForm::Stabilised;
        c.pressure.source = Source::Density { relaxation: 0.2 };
        c.pressure.compressibility = 4.5e-10;
        c.collision = Some(Collision {
            distance: 0.5,
            restitution: 0.2,
        });
        c
    }
}

impl Param {
    /// The case file's table and key of a [`Config`] parameter (the serde
    /// names of its group and field; `.` descends into an enum's table, `*`
    /// is whichever variant the file names), `None` for a parameter the
    /// builders check. The harness points its messages at this key.
    pub const fn config_key(self) -> Option<(&'static str, &'static str)> {
        Some(match self {
            Param::L0 => ("kernel", "l0_m"),
            Param::ReSmall => ("kernel", "re_small_l0"),
            Param::ReLap => ("kernel", "re_lap_l0"),
            Param::Courant => ("time", "courant"),
            Param::DtMax => ("time", "dt_max_s"),
            Param::BodyCourant => ("time", "body_courant"),
            Param::ContactCourant => ("time", "contact_courant"),
            Param::StepChange => ("time", "step_change"),
            Param::Rho => ("physics", "water_density_kg_m3"),
            Param::Gx => ("physics", "gravity_x_m_s2"),
            Param::Gy => ("physics", "gravity_y_m_s2"),
            Param::Nu => ("physics", "viscosity_m2_s"),
            Param::Beta => ("surface", "beta"),
            Param::SurfaceThreshold => ("surface", "test.distribution.threshold_l0"),
            Param::Compressibility => ("pressure", "compressibility_per_pa"),
            Param::Relaxation => ("pressure", "source.*.relaxation"),
            Param::DensityTime => ("pressure", "source.divergence.density_time_s"),
            Param::OperatorBlend => ("pressure", "operator.projection.blend"),
            Param::Solver => ("linear_solver", "kind"),
            Param::Tolerance => ("linear_solver", "tolerance"),
            Param::MaxIterations => ("linear_solver", "max_iterations"),
            Param::CollisionDistance => ("collision", "distance_l0"),
            Param::CollisionRestitution => ("collision", "restitution"),
            Param::ShiftingCoefficient => ("shifting", "coefficient"),
            _ => return None,
        })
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
        positive(self.kernel.l0, Param::L0)?;
        if !(self.kernel.re_small.is_finite()
            && self.kernel.re_small > 1.0
            && self.kernel.re_small <= 64.0)
        {
            return Err(bad(Param::ReSmall, "must be in (1, 64] l0"));
        }
        if !(self.kernel.re_lap.is_finite()
            && self.kernel.re_lap > 1.0
            && self.kernel.re_lap <= 64.0)
        {
            return Err(bad(Param::ReLap, "must be in (1, 64] l0"));
        }
        if !(self.surface.beta > 0.0 && self.surface.beta < 1.0) {
            return Err(bad(Param::Beta, "must be in (0, 1)"));
        }
        positive(self.time.courant, Param::Courant)?;
        if self.time.courant > 1.0 {
            return Err(bad(Param::Courant, "must be <= 1"));
        }
        positive(self.time.dt_max, Param::DtMax)?;
        positive(self.physics.rho, Param::Rho)?;
        if !self.physics.gx.is_finite() {
            return Err(bad(Param::Gx, "must be finite"));
        }
        if !self.physics.gy.is_finite() {
            return Err(bad(Param::Gy, "must be finite"));
        }
        if !(self.physics.nu.is_finite() && self.physics.nu >= 0.0) {
            return Err(bad(Param::Nu, "must be finite and >= 0"));
        }
        if !(self.linear_solver.tolerance.is_finite()
            && self.linear_solver.tolerance > 0.0
            && self.linear_solver.tolerance < 1.0)
        {
            return Err(bad(Param::Tolerance, "must be in (0, 1)"));
        }
        if self.linear_solver.max_iterations == 0 {
            return Err(bad(Param::MaxIterations, "must be >= 1"));
        }
        if !(self.pressure.source.relaxation().is_finite()
            && self.pressure.source.relaxation() > 0.0
            && self.pressure.source.relaxation() <= 1.0)
        {
            return Err(bad(Param::Relaxation, "must be in (0, 1]"));
        }
        if !(self.pressure.compressibility.is_finite() && self.pressure.compressibility >= 0.0) {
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
        if let SurfaceTest::Distribution { threshold } = self.surface.test {
            if !(threshold.is_finite() && threshold > 0.0) {
                return Err(bad(Param::SurfaceThreshold, "must be > 0 l0"));
            }
        }
        if !(self.time.body_courant.is_finite()
            && self.time.body_courant >= 0.0
            && self.time.body_courant <= 1.0)
        {
            return Err(bad(Param::BodyCourant, "must be in [0, 1]"));
        }
        if !(self.time.contact_courant.is_finite()
            && self.time.contact_courant >= 0.0
            && self.time.contact_courant <= 1.0)
        {
            return Err(bad(Param::ContactCourant, "must be in [0, 1]"));
        }
        if !(self.time.step_change > 0.0 && self.time.step_change <= 1.0) {
            return Err(bad(Param::StepChange, "must be in (0, 1]"));
        }
        if !(self.pressure.source.density_time().is_finite()
            && self.pressure.source.density_time() >= 0.0)
        {
            return Err(bad(Param::DensityTime, "must be finite and >= 0"));
        }
        if let Some(sh) = self.shifting {
            if !(sh.coefficient.is_finite() && sh.coefficient > 0.0 && sh.coefficient <= 0.5) {
                return Err(bad(Param::ShiftingCoefficient, "must be in (0, 0.5]"));
            }
        }
        if let PpeOperator::Projection { blend } = self.pressure.operator {
            if !(0.0..=1.0).contains(&blend) {
                return Err(bad(Param::OperatorBlend, "must be in [0, 1]"));
            }
            if self.linear_solver.kind == LinearSolverKind::PcgSgs {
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
