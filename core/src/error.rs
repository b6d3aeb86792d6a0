//! Typed errors of the public API.

/// A per-particle field named in [`Error::NonFinite`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Field {
    /// Position, x component.
    X,
    /// Position, y component.
    Y,
    /// Velocity, x component.
    U,
    /// Velocity, y component.
    V,
    /// Pressure.
    P,
    /// Time step (not a particle field; `particle` is 0).
    Dt,
}

/// Everything that can go wrong in the solver. No public function panics.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Error {
    /// A fixed-capacity store is full. `what` names it ("particles",
    /// "matrix entries", "grid cells", "bodies", "gauges").
    CapacityExceeded {
        /// Which store.
        what: &'static str,
        /// Its capacity.
        capacity: usize,
    },
    /// A configuration or geometry value is out of range.
    InvalidParameter {
        /// The parameter's name, as in [`crate::Config`] (e.g. `"beta"`).
        name: &'static str,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A value became NaN or infinite.
    NonFinite {
        /// Step number at which it was found.
        step: u32,
        /// Particle index.
        particle: usize,
        /// Which field.
        field: Field,
    },
    /// The pressure solve did not reach its tolerance and
    /// [`crate::Config::require_convergence`] is set.
    SolverNotConverged {
        /// Step number.
        step: u32,
        /// Iterations taken.
        iterations: u32,
        /// Relative residual reached.
        residual: f32,
    },
    /// A rigid-body particle (or a particle being added) lies outside the
    /// grid domain. Fluid particles that leave are dropped and counted instead.
    OutOfDomain {
        /// Particle index (or the count of particles so far, when adding).
        particle: usize,
    },
    /// A body index that does not exist.
    UnknownBody {
        /// The index given.
        body: usize,
    },
    /// [`crate::Solver::step`] or a builder was called before
    /// [`crate::Solver::reset`] gave a configuration.
    NotConfigured,
    /// The time step is too small for the clock: `time + dt == time` in
    /// f32, so the simulated time would stop advancing (a tiny `dt_max`,
    /// `courant` or a huge viscosity). Nothing was changed.
    Stalled {
        /// Step number.
        step: u32,
        /// Simulated time (s).
        time: f32,
        /// The step the scheme asked for (s).
        dt: f32,
    },
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Error::CapacityExceeded { what, capacity } => {
                write!(f, "capacity exceeded: {what} (capacity {capacity})")
            }
            Error::InvalidParameter { name, reason } => write!(f, "invalid parameter `{name}`: {reason}"),
            Error::NonFinite { step, particle, field } => {
                write!(f, "non-finite {field:?} at step {step}, particle {particle}")
            }
            Error::SolverNotConverged { step, iterations, residual } => write!(
                f,
                "pressure solve did not converge at step {step}: {iterations} iterations, relative residual {residual:e}"
            ),
            Error::OutOfDomain { particle } => write!(f, "particle {particle} is outside the grid domain"),
            Error::UnknownBody { body } => write!(f, "unknown body {body}"),
            Error::NotConfigured => write!(f, "solver used before reset() gave it a configuration"),
            Error::Stalled { step, time, dt } => write!(
                f,
                "the time step {dt:e} s no longer advances the time {time} s (step {step}): the clock has stalled"
            ),
        }
    }
}
