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

/// The parameter an [`Error::InvalidParameter`] names: a field of
/// [`crate::Config`] or of a case builder. A typed name, so that a front end
/// maps each to its own input (a key of a case file) with an exhaustive
/// `match` instead of comparing strings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Param {
    /// The particle spacing (`l0`).
    L0,
    /// The small influence radius (eq. 5, 8, 19) (`re_small`).
    ReSmall,
    /// The Laplacian's influence radius (eq. 9) (`re_lap`).
    ReLap,
    /// The free-surface threshold on the number density (eq. 19) (`beta`).
    Beta,
    /// The Courant number (eq. 20) (`courant`).
    Courant,
    /// The largest time step (`dt_max`).
    DtMax,
    /// The water density (`rho`).
    Rho,
    /// Gravity, x (`gx`).
    Gx,
    /// Gravity, y (`gy`).
    Gy,
    /// The kinematic viscosity (`nu`).
    Nu,
    /// The PPE solver's relative tolerance (`tolerance`).
    Tolerance,
    /// The PPE solver's iteration limit (`max_iterations`).
    MaxIterations,
    /// The source term's relaxation (eq. 9) (`relaxation`).
    Relaxation,
    /// The artificial compressibility of the PPE (`compressibility`).
    Compressibility,
    /// The collision model's distance (`collision.distance`).
    CollisionDistance,
    /// The collision model's restitution (`collision.restitution`).
    CollisionRestitution,
    /// The distribution surface test's threshold (`surface.threshold`).
    SurfaceThreshold,
    /// The body's Courant limit (`body_courant`).
    BodyCourant,
    /// The density source's time scale (`density_time`).
    DensityTime,
    /// The particle shifting coefficient (`shifting.coefficient`).
    ShiftingCoefficient,
    /// The projection operator's blend (`operator.blend`).
    OperatorBlend,
    /// The PPE solver kind (`solver`).
    Solver,
    /// The grid domain, left (`domain.xmin`).
    DomainXmin,
    /// The grid domain, bottom (`domain.ymin`).
    DomainYmin,
    /// The grid domain, right (`domain.xmax`).
    DomainXmax,
    /// The grid domain, top (`domain.ymax`).
    DomainYmax,
    /// The plate's incident angle (`angle_deg`).
    AngleDeg,
    /// A rigid body's density (`body density`).
    BodyDensity,
    /// A rigid body's position (`body position`).
    BodyPosition,
    /// A rigid body's particle counts (`body size`).
    BodySize,
    /// A rigid body's velocity (`body velocity`).
    BodyVelocity,
    /// The neighbour grid's cell size (`cell size`).
    CellSize,
    /// A coarse level of the PPE preconditioner (`coarse level`).
    CoarseLevel,
    /// The block's density (`density`).
    Density,
    /// The fluid's columns (`fluid_nx`).
    FluidNx,
    /// The gap between body and water (`gap`).
    Gap,
    /// The room above the body (`headroom`).
    Headroom,
    /// A gauge's sensing face (`gauge face`).
    GaugeFace,
    /// A gauge's position (`gauge position`).
    GaugePosition,
    /// A gauge's time constant (`gauge time constant`).
    GaugeTimeConstant,
    /// A particle's kind (`kind`).
    Kind,
    /// A particle's state (`particle`).
    Particle,
    /// An influence radius (`re`).
    Re,
    /// A PPE matrix row (`row`).
    Row,
    /// The tank's inner width (`tank.inner_width`).
    TankInnerWidth,
    /// The tank's wall layers (`tank.wall_layers`).
    TankWallLayers,
    /// The tank's widths (`tank_widths`).
    TankWidths,
    /// The triangular pool's layout (`triangular pool`).
    TriangularPool,
    /// The plate's entry velocity (`velocity`).
    Velocity,
    /// The water column's width (dam break, still water) (`width`).
    Width,
}

impl Param {
    /// Every parameter, in declaration order.
    pub const ALL: [Param; 50] = [
        Param::L0,
        Param::ReSmall,
        Param::ReLap,
        Param::Beta,
        Param::Courant,
        Param::DtMax,
        Param::Rho,
        Param::Gx,
        Param::Gy,
        Param::Nu,
        Param::Tolerance,
        Param::MaxIterations,
        Param::Relaxation,
        Param::Compressibility,
        Param::CollisionDistance,
        Param::CollisionRestitution,
        Param::SurfaceThreshold,
        Param::BodyCourant,
        Param::DensityTime,
        Param::ShiftingCoefficient,
        Param::OperatorBlend,
        Param::Solver,
        Param::DomainXmin,
        Param::DomainYmin,
        Param::DomainXmax,
        Param::DomainYmax,
        Param::AngleDeg,
        Param::BodyDensity,
        Param::BodyPosition,
        Param::BodySize,
        Param::BodyVelocity,
        Param::CellSize,
        Param::CoarseLevel,
        Param::Density,
        Param::FluidNx,
        Param::Gap,
        Param::Headroom,
        Param::GaugeFace,
        Param::GaugePosition,
        Param::GaugeTimeConstant,
        Param::Kind,
        Param::Particle,
        Param::Re,
        Param::Row,
        Param::TankInnerWidth,
        Param::TankWallLayers,
        Param::TankWidths,
        Param::TriangularPool,
        Param::Velocity,
        Param::Width,
    ];

    /// The parameter's name as in [`crate::Config`] or the builder (the
    /// text of [`Error`]'s `Display`).
    pub const fn as_str(self) -> &'static str {
        match self {
            Param::L0 => "l0",
            Param::ReSmall => "re_small",
            Param::ReLap => "re_lap",
            Param::Beta => "beta",
            Param::Courant => "courant",
            Param::DtMax => "dt_max",
            Param::Rho => "rho",
            Param::Gx => "gx",
            Param::Gy => "gy",
            Param::Nu => "nu",
            Param::Tolerance => "tolerance",
            Param::MaxIterations => "max_iterations",
            Param::Relaxation => "relaxation",
            Param::Compressibility => "compressibility",
            Param::CollisionDistance => "collision.distance",
            Param::CollisionRestitution => "collision.restitution",
            Param::SurfaceThreshold => "surface.threshold",
            Param::BodyCourant => "body_courant",
            Param::DensityTime => "density_time",
            Param::ShiftingCoefficient => "shifting.coefficient",
            Param::OperatorBlend => "operator.blend",
            Param::Solver => "solver",
            Param::DomainXmin => "domain.xmin",
            Param::DomainYmin => "domain.ymin",
            Param::DomainXmax => "domain.xmax",
            Param::DomainYmax => "domain.ymax",
            Param::AngleDeg => "angle_deg",
            Param::BodyDensity => "body density",
            Param::BodyPosition => "body position",
            Param::BodySize => "body size",
            Param::BodyVelocity => "body velocity",
            Param::CellSize => "cell size",
            Param::CoarseLevel => "coarse level",
            Param::Density => "density",
            Param::FluidNx => "fluid_nx",
            Param::Gap => "gap",
            Param::Headroom => "headroom",
            Param::GaugeFace => "gauge face",
            Param::GaugePosition => "gauge position",
            Param::GaugeTimeConstant => "gauge time constant",
            Param::Kind => "kind",
            Param::Particle => "particle",
            Param::Re => "re",
            Param::Row => "row",
            Param::TankInnerWidth => "tank.inner_width",
            Param::TankWallLayers => "tank.wall_layers",
            Param::TankWidths => "tank_widths",
            Param::TriangularPool => "triangular pool",
            Param::Velocity => "velocity",
            Param::Width => "width",
        }
    }
}

impl core::fmt::Display for Param {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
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
        /// The parameter (its `Display` is the name in [`crate::Config`], e.g. `beta`).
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
