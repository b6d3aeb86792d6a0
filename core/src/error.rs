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

/// A parameter of [`crate::Config`], named by its case-file table and key
/// (the serde names of its group and field): the check that rejects a value
/// names it where it stands, so that a new knob needs no entry elsewhere.
/// In `key`, `.` descends into an enum's table and `*` stands for whichever
/// variant the file names (`source.*.relaxation`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ConfigKey {
    /// The group's table (`time`).
    pub table: &'static str,
    /// The key in it (`dt_max_s`).
    pub key: &'static str,
}

/// Declares [`Param`] with its list [`Param::ALL`] and names
/// [`Param::as_str`] from one table, so that they cannot disagree.
macro_rules! params {
    ($($(#[$doc:meta])* $variant:ident => $name:literal,)*) => {
        /// The parameter an [`Error::InvalidParameter`] names: a field of
        /// [`crate::Config`] (by its case-file key) or of a case builder. A
        /// typed name, so that a front end maps each to its own input (a key
        /// of a case file) with an exhaustive `match` instead of comparing
        /// strings.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub enum Param {
            /// A field of [`crate::Config`].
            Config(ConfigKey),
            $($(#[$doc])* $variant,)*
        }

        impl Param {
            /// Every parameter not named by a [`ConfigKey`] (builders',
            /// the domain's, API arguments), in declaration order.
            pub const ALL: &[Param] = &[$(Param::$variant,)*];

            /// The parameter's name: the key of a [`crate::Config`] field
            /// (`dt_max_s`), the builder's name of another (`angle_deg`).
            pub const fn as_str(self) -> &'static str {
                match self {
                    Param::Config(k) => k.key,
                    $(Param::$variant => $name,)*
                }
            }

            /// The case file's table and key of a [`crate::Config`]
            /// parameter, `None` for a parameter the builders check. The
            /// harness points its messages at this key.
            pub const fn config_key(self) -> Option<(&'static str, &'static str)> {
                match self {
                    Param::Config(k) => Some((k.table, k.key)),
                    _ => None,
                }
            }

            /// Whether the parameter is a side of the grid domain (derived by the
            /// builders from the tank, not set directly).
            pub const fn is_domain(self) -> bool {
                matches!(
                    self,
                    Param::DomainXmin | Param::DomainYmin | Param::DomainXmax | Param::DomainYmax
                )
            }
        }
    };
}

params! {
    /// The grid domain, left (`domain.xmin`).
    DomainXmin => "domain.xmin",
    /// The grid domain, bottom (`domain.ymin`).
    DomainYmin => "domain.ymin",
    /// The grid domain, right (`domain.xmax`).
    DomainXmax => "domain.xmax",
    /// The grid domain, top (`domain.ymax`).
    DomainYmax => "domain.ymax",
    /// The plate's incident angle (`angle_deg`).
    AngleDeg => "angle_deg",
    /// A rigid body's density (`body density`).
    BodyDensity => "body density",
    /// A rigid body's position (`body position`).
    BodyPosition => "body position",
    /// A rigid body's particle counts (`body size`).
    BodySize => "body size",
    /// A rigid body's velocity (`body velocity`).
    BodyVelocity => "body velocity",
    /// The neighbour grid's cell size (`cell size`).
    CellSize => "cell size",
    /// A coarse level of the PPE preconditioner (`coarse level`).
    CoarseLevel => "coarse level",
    /// The wedge's deadrise angle (`deadrise`): a [`crate::Shape::Wedge`]'s
    /// in rad, a wedge case's in degrees.
    Deadrise => "deadrise",
    /// The block's density (`density`).
    Density => "density",
    /// The fluid's columns (`fluid_nx`).
    FluidNx => "fluid_nx",
    /// The gap between body and water (`gap`).
    Gap => "gap",
    /// The room above the body (`headroom`).
    Headroom => "headroom",
    /// A gauge's sensing face (`gauge face`).
    GaugeFace => "gauge face",
    /// A gauge's position (`gauge position`).
    GaugePosition => "gauge position",
    /// A gauge's time constant (`gauge time constant`).
    GaugeTimeConstant => "gauge time constant",
    /// A particle's kind (`kind`).
    Kind => "kind",
    /// A particle's state (`particle`).
    Particle => "particle",
    /// An influence radius (`re`).
    Re => "re",
    /// A PPE matrix row (`row`).
    Row => "row",
    /// The tank's inner width (`tank.inner_width`).
    TankInnerWidth => "tank.inner_width",
    /// The tank's wall layers (`tank.wall_layers`).
    TankWallLayers => "tank.wall_layers",
    /// The tank's widths (`tank_widths`).
    TankWidths => "tank_widths",
    /// The triangular pool's layout (`triangular pool`).
    TriangularPool => "triangular pool",
    /// The plate's entry velocity (`velocity`).
    Velocity => "velocity",
    /// The water column's width (dam break, still water) (`width`).
    Width => "width",
    /// The wedge's width, from its face particles and layers (`wedge width`).
    WedgeWidth => "wedge width",
}

impl core::fmt::Display for Param {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Param::Config(k) => write!(f, "{}.{}", k.table, k.key),
            other => f.write_str(other.as_str()),
        }
    }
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
        /// The parameter (its `Display` is a case-file key, e.g. `surface.beta`, or a builder's name).
        name: Param,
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
    /// [`crate::config::LinearSolver::require_convergence`] is set.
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
    /// A gauge index that does not exist.
    UnknownGauge {
        /// The index given.
        gauge: usize,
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
            Error::UnknownGauge { gauge } => write!(f, "unknown gauge {gauge}"),
            Error::NotConfigured => write!(f, "solver used before reset() gave it a configuration"),
            Error::Stalled { step, time, dt } => write!(
                f,
                "the time step {dt:e} s no longer advances the time {time} s (step {step}): the clock has stalled"
            ),
        }
    }
}

/// `Ok` if `ok`, else the [`Error::InvalidParameter`] naming `name` with
/// `reason`: the checks of the public functions' arguments.
#[inline]
pub(crate) fn require(ok: bool, name: Param, reason: &'static str) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter { name, reason })
    }
}

/// A finite value `>= 0`, else the [`Error::InvalidParameter`] naming `name`.
pub(crate) fn non_negative(v: f32, name: Param) -> Result<(), Error> {
    require(v.is_finite() && v >= 0.0, name, "must be finite and >= 0")
}

/// `Ok` if `ok`, else the [`Error::CapacityExceeded`] of the store `what`
/// (of `capacity` items).
#[inline]
pub(crate) fn fits(ok: bool, what: &'static str, capacity: usize) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Error::CapacityExceeded { what, capacity })
    }
}
