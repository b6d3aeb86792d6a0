//! The mechanical-energy budget of a run, per metre of depth (J/m).
//!
//! A particle stands for a square of side `l0` and unit depth, so its mass
//! is `rho l0^2` (kg/m). The state energies are
//! - fluid: kinetic `sum 1/2 m |u|^2` and potential `-sum m g.r` (zero at
//!   the origin);
//! - free bodies: `1/2 M |V|^2 + 1/2 I omega^2` with `M = rho_b l0^2 n` and
//!   `I = rho_b l0^2 sum |q|^2` (17), and `-M g.r_g`.
//!
//! The work terms are summed over the steps by the solver:
//! - `forced`: work done on the fluid by the forced bodies (the plate),
//!   `dt U . (-F)` with `F` the pressure force on the body
//!   ([`crate::rigid::Body::fx`]);
//! - `gravity`: work of gravity on the fluid, `dt sum m g.u^{n+1}` (which is
//!   minus the change of the potential energy, since `r^{n+1} = r^n + dt
//!   u^{n+1}` by (8) and (12));
//! - `pressure`: the change of the fluid's kinetic energy made by the
//!   correction (10)-(11), `sum 1/2 m (|u^{n+1}|^2 - |u*|^2)`: the work of
//!   all pressure forces on the fluid (from fluid, walls and bodies);
//! - `collision`: the change of kinetic energy made by the collision model
//!   (never positive for a restitution below 1).
//!
//! No external energy reaches the fluid but through the forced bodies, so a
//! scheme that is consistent with energy keeps
//! `E_fluid + E_bodies <= E(0) + forced` (the projection of an
//! incompressible step only removes kinetic energy). The sums are in `f64`
//! (IEEE, so the same on every target) and do not feed back into the state.

/// Cumulative work terms (J/m), see the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Work {
    /// Work done on the fluid by forced bodies.
    pub forced: f64,
    /// Work of gravity on the fluid.
    pub gravity: f64,
    /// Kinetic energy added to the fluid by the pressure correction.
    pub pressure: f64,
    /// Kinetic energy added to the fluid by the collision model.
    pub collision: f64,
    /// Potential energy added to the fluid by particle shifting.
    pub shifting: f64,
}

impl Work {
    /// All zero (`const`, for [`crate::Solver::new`]).
    pub const ZERO: Work = Work {
        forced: 0.0,
        gravity: 0.0,
        pressure: 0.0,
        collision: 0.0,
        shifting: 0.0,
    };
}

/// The energy state and the work done so far (J/m).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Energy {
    /// Kinetic energy of the active fluid particles.
    pub fluid_kinetic: f64,
    /// Potential energy of the active fluid particles (zero at the origin).
    pub fluid_potential: f64,
    /// Kinetic energy of the free bodies (translation and rotation).
    pub bodies_kinetic: f64,
    /// Potential energy of the free bodies.
    pub bodies_potential: f64,
    /// Work done so far.
    pub work: Work,
}

impl Energy {
    /// Mechanical energy of the fluid and the free bodies.
    pub fn total(&self) -> f64 {
        self.fluid_kinetic + self.fluid_potential + self.bodies_kinetic + self.bodies_potential
    }

    /// `total - initial.total - work done by the forced bodies since
    /// `initial``: the energy the scheme has created (positive) or removed
    /// (negative) on its own.
    pub fn excess_over(&self, initial: &Energy) -> f64 {
        self.total() - initial.total() - (self.work.forced - initial.work.forced)
    }
}
