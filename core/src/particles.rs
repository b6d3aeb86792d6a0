//! Particle storage: a structure of fixed-size arrays.

/// What a particle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum Kind {
    /// Water: moves, takes part in every operator.
    Fluid = 0,
    /// Wall: never moves; an unknown of the PPE and a neighbour in the
    /// gradient, so it repels the fluid.
    Wall = 1,
    /// Dummy wall: never moves; counted in the number density only, so the
    /// wall particles in front of it see a full neighbourhood.
    Dummy = 2,
    /// Belongs to a rigid body (see [`crate::rigid`]).
    Rigid = 3,
}

impl Kind {
    /// Whether a particle of this kind is a neighbour in the pressure terms:
    /// the PPE's Laplacian (6)(9), the pressure gradient (4), the velocity
    /// divergence and particle shifting. Every kind is but the dummy, which is
    /// counted in the number density (5) only. The one home of that rule.
    #[inline(always)]
    pub const fn in_pressure_terms(self) -> bool {
        !matches!(self, Kind::Dummy)
    }
}

/// Bit of [`Particles::flags`]: the particle takes part in the computation.
pub const ACTIVE: u8 = 1;
/// Bit of [`Particles::flags`]: free-surface particle, eq. (19).
pub const SURFACE: u8 = 2;
/// Bit of [`Particles::flags`]: an unknown of this step's PPE.
pub const UNKNOWN: u8 = 4;
/// Bit of [`Particles::flags`], a diagnostic: a free-surface particle whose
/// neighbours surround it in all eight directions
/// (`operators::surrounded`), so one that is not at a free surface.
pub const ENCLOSED: u8 = 8;
/// Bit of [`Particles::flags`], a diagnostic: the PPE gave this particle a
/// negative pressure this step, which the clamp set to 0.
pub const CLAMPED: u8 = 16;

/// Structure-of-arrays storage for up to `N` particles (SI units).
pub struct Particles<const N: usize> {
    /// Number of particles in use.
    pub len: usize,
    /// Position x (m).
    pub x: [f32; N],
    /// Position y (m).
    pub y: [f32; N],
    /// Velocity x (m/s).
    pub u: [f32; N],
    /// Velocity y (m/s).
    pub v: [f32; N],
    /// Pressure (Pa).
    pub p: [f32; N],
    /// Particle number density `n*` of the last step, eq. (5).
    pub n: [f32; N],
    /// Kind of each particle.
    pub kind: [Kind; N],
    /// Body index of rigid particles (0 otherwise).
    pub body: [u8; N],
    /// Bit flags: [`ACTIVE`], [`SURFACE`], [`UNKNOWN`].
    pub flags: [u8; N],
}

impl<const N: usize> Particles<N> {
    /// Its positions and velocities, as one view.
    pub fn kinematics(&mut self) -> Kinematics<'_> {
        Kinematics::new(&mut self.x, &mut self.y, &mut self.u, &mut self.v)
    }

    /// Empty storage; all zero bits, so a `static` of it lives in `.bss`.
    pub const fn new() -> Self {
        Particles {
            len: 0,
            x: [0.0; N],
            y: [0.0; N],
            u: [0.0; N],
            v: [0.0; N],
            p: [0.0; N],
            n: [0.0; N],
            kind: [Kind::Fluid; N],
            body: [0; N],
            flags: [0; N],
        }
    }

    /// Whether particle `i` takes part in the computation (`false` past
    /// the capacity).
    #[inline(always)]
    pub fn active(&self, i: usize) -> bool {
        self.flags.get(i).is_some_and(|f| f & ACTIVE != 0)
    }
}

impl<const N: usize> Default for Particles<N> {
    fn default() -> Self {
        Self::new()
    }
}

/// Mutable positions and velocities of particles: the arrays of
/// [`Particles`] ([`Particles::kinematics`]) or a caller's own. What a
/// rigid body reads and writes, (13)-(18) ([`crate::rigid`]); it touches
/// only its run `start..start + count` of them.
///
/// ```
/// use mps_core::particles::Kinematics;
/// let (mut x, mut y, mut u, mut v) = ([0.0f32; 4], [0.0f32; 4], [0.0f32; 4], [0.0f32; 4]);
/// let k = Kinematics::new(&mut x, &mut y, &mut u, &mut v);
/// assert_eq!(k.len(), 4);
/// ```
pub struct Kinematics<'a> {
    /// Positions, x (m).
    pub x: &'a mut [f32],
    /// Positions, y (m).
    pub y: &'a mut [f32],
    /// Velocities, x (m/s).
    pub u: &'a mut [f32],
    /// Velocities, y (m/s).
    pub v: &'a mut [f32],
}

impl<'a> Kinematics<'a> {
    /// The view of four arrays.
    pub fn new(x: &'a mut [f32], y: &'a mut [f32], u: &'a mut [f32], v: &'a mut [f32]) -> Self {
        Kinematics { x, y, u, v }
    }
    /// Particles that all four arrays hold.
    pub fn len(&self) -> usize {
        self.x
            .len()
            .min(self.y.len())
            .min(self.u.len())
            .min(self.v.len())
    }
    /// Whether they hold none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
