//! Physical and numerical parameters of a run, in the groups of a case
//! file, with their validation ([`Config::validate`]).
//!
//! Each group holds its fields, its `DEFAULT`, its all-zero placeholder and
//! its check, which names a rejected field by its case-file key
//! ([`crate::ConfigKey`]): a new knob is a field and its lines in these
//! three, in this file, and nothing else in the core.

pub(crate) mod check;
mod choices;

use crate::error::{non_negative, require, Error};
use check::{key, positive};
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

impl Kernel {
    /// The paper's radii (2.1 and 4.0 `l0`) at `l0` = 1 cm.
    pub const DEFAULT: Kernel = Kernel {
        l0: 0.01,
        re_small: 2.1,
        re_lap: 4.0,
    };
    const ZEROED: Kernel = Kernel {
        l0: 0.0,
        re_small: 0.0,
        re_lap: 0.0,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("kernel");
        positive(self.l0, k("l0_m"))?;
        // `kernel::Lattice::new` takes radii in (1, 64] l0.
        require(
            self.re_small.is_finite() && self.re_small > 1.0 && self.re_small <= 64.0,
            k("re_small_l0"),
            "must be in (1, 64] l0",
        )?;
        require(
            self.re_lap.is_finite() && self.re_lap > 1.0 && self.re_lap <= 64.0,
            k("re_lap_l0"),
            "must be in (1, 64] l0",
        )
    }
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
    /// Limit of the explicit viscosity's diffusion number: `dt <=
    /// viscous_number l0^2 / nu` when `nu > 0` (default 0.2); `> 0`.
    pub viscous_number: f32,
}

impl TimeStep {
    /// `C` = 0.2, `dt <= 1 ms`, `C_b` = 0.05, no contact limit, a fifth a step.
    pub const DEFAULT: TimeStep = TimeStep {
        courant: 0.2,
        dt_max: 1.0e-3,
        body_courant: 0.05,
        contact_courant: 0.0,
        step_change: 0.2,
        viscous_number: 0.2,
    };
    const ZEROED: TimeStep = TimeStep {
        courant: 0.0,
        dt_max: 0.0,
        body_courant: 0.0,
        contact_courant: 0.0,
        step_change: 0.0,
        viscous_number: 0.0,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("time");
        positive(self.courant, k("courant"))?;
        require(self.courant <= 1.0, k("courant"), "must be <= 1")?;
        positive(self.dt_max, k("dt_max_s"))?;
        let unit = |v: f32| v.is_finite() && (0.0..=1.0).contains(&v);
        require(
            unit(self.body_courant),
            k("body_courant"),
            "must be in [0, 1]",
        )?;
        require(
            unit(self.contact_courant),
            k("contact_courant"),
            "must be in [0, 1]",
        )?;
        require(
            self.step_change > 0.0 && self.step_change <= 1.0,
            k("step_change"),
            "must be in (0, 1]",
        )?;
        positive(self.viscous_number, k("viscous_number"))
    }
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

impl Physics {
    /// Water, standard gravity downwards, no viscosity (the paper's).
    pub const DEFAULT: Physics = Physics {
        rho: 1000.0,
        gx: 0.0,
        gy: -9.81,
        nu: 0.0,
    };
    const ZEROED: Physics = Physics {
        rho: 0.0,
        gx: 0.0,
        gy: 0.0,
        nu: 0.0,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("physics");
        positive(self.rho, k("water_density_kg_m3"))?;
        require(self.gx.is_finite(), k("gravity_x_m_s2"), "must be finite")?;
        require(self.gy.is_finite(), k("gravity_y_m_s2"), "must be finite")?;
        non_negative(self.nu, k("viscosity_m2_s"))
    }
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

impl Surface {
    /// Eq. (19) alone with `beta` = 0.97, wall particles always unknowns.
    pub const DEFAULT: Surface = Surface {
        test: SurfaceTest::NumberDensity,
        beta: 0.97,
        wall_surface: false,
    };
    const ZEROED: Surface = Surface {
        test: SurfaceTest::NumberDensity,
        beta: 0.0,
        wall_surface: false,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("surface");
        require(
            self.beta > 0.0 && self.beta < 1.0,
            k("beta"),
            "must be in (0, 1)",
        )?;
        if let SurfaceTest::Distribution { threshold } = self.test {
            require(
                threshold.is_finite() && threshold > 0.0,
                k("test.distribution.threshold_l0"),
                "must be > 0 l0",
            )?;
        }
        Ok(())
    }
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

impl Pressure {
    /// The energy-consistent projection: the pairwise gradient, the
    /// divergence source (relaxation 0.05, density time 0.01 s), the
    /// projection operator with blend 0.5, compressibility 4.5e-10 /Pa.
    pub const DEFAULT: Pressure = Pressure {
        gradient: GradientForm::Pairwise,
        source: Source::Divergence {
            relaxation: 0.05,
            density_time: 0.01,
        },
        operator: PpeOperator::Projection { blend: 0.5 },
        compressibility: 4.5e-10,
        clamp_negative: true,
    };
    const ZEROED: Pressure = Pressure {
        gradient: GradientForm::Printed,
        source: Source::Density { relaxation: 0.0 },
        operator: PpeOperator::Laplacian,
        compressibility: 0.0,
        clamp_negative: false,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("pressure");
        let gamma = self.source.relaxation();
        require(
            gamma.is_finite() && gamma > 0.0 && gamma <= 1.0,
            k("source.*.relaxation"),
            "must be in (0, 1]",
        )?;
        let t = self.source.density_time();
        non_negative(t, k("source.divergence.density_time_s"))?;
        if let PpeOperator::Projection { blend } = self.operator {
            require(
                (0.0..=1.0).contains(&blend),
                k("operator.projection.blend"),
                "must be in [0, 1]",
            )?;
        }
        non_negative(self.compressibility, k("compressibility_per_pa"))
    }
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

impl LinearSolver {
    /// Diagonal PCG to a relative residual of 1e-5, at most 2000 iterations.
    pub const DEFAULT: LinearSolver = LinearSolver {
        kind: LinearSolverKind::Pcg,
        tolerance: 1.0e-5,
        max_iterations: 2000,
        require_convergence: false,
    };
    const ZEROED: LinearSolver = LinearSolver {
        kind: LinearSolverKind::Jacobi,
        tolerance: 0.0,
        max_iterations: 0,
        require_convergence: false,
    };

    fn check(&self) -> Result<(), Error> {
        let k = key("linear_solver");
        require(
            self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0,
            k("tolerance"),
            "must be in (0, 1)",
        )?;
        require(
            self.max_iterations >= 1,
            k("max_iterations"),
            "must be >= 1",
        )
    }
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
    /// [`Config::default`], as a constant: each group's `DEFAULT`.
    pub const DEFAULT: Config = Config {
        kernel: Kernel::DEFAULT,
        time: TimeStep::DEFAULT,
        physics: Physics::DEFAULT,
        surface: Surface::DEFAULT,
        pressure: Pressure::DEFAULT,
        linear_solver: LinearSolver::DEFAULT,
        collision: None,
        shifting: None,
        domain: Domain {
            xmin: -1.0,
            ymin: -1.0,
            xmax: 1.0,
            ymax: 1.0,
        },
    };

    /// Every number 0, every enum at its first variant, every option off:
    /// all zero bits, so that a `static` [`crate::Solver`] (which holds its
    /// configuration) sits in `.bss`, not in flash. Not a valid
    /// configuration: the solver's placeholder until it is configured.
    pub(crate) const ZEROED: Config = Config {
        kernel: Kernel::ZEROED,
        time: TimeStep::ZEROED,
        physics: Physics::ZEROED,
        surface: Surface::ZEROED,
        pressure: Pressure::ZEROED,
        linear_solver: LinearSolver::ZEROED,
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

/// Each group's default is its `DEFAULT` (what a case file's left-out keys
/// take).
macro_rules! group_defaults {
    ($($ty:ident),*) => {
        $(impl Default for $ty {
            fn default() -> $ty {
                $ty::DEFAULT
            }
        })*
    };
}

group_defaults!(Kernel, TimeStep, Physics, Surface, Pressure, LinearSolver);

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
