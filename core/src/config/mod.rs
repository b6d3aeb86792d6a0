//! Physical and numerical parameters of a run, in the groups of a case
//! file, with their validation ([`Config::validate`]).

mod check;
mod choices;

pub use choices::*;

/// The kernel of the particle interactions: the spacing and the radii.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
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
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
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
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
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
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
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
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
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
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct LinearSolver {
    /// Which solver.
    pub kind: LinearSolverKind,
    /// Relative-residual tolerance of the solve (`||b - Ax|| / ||b||`).
    pub tolerance: f32,
    /// Iteration cap of the solve.
    pub max_iterations: u32,
    /// Return [`crate::Error::SolverNotConverged`] instead of only flagging it.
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
