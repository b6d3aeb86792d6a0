//! Rigid bodies, eqs. (13)-(18) (Koshizuka et al. 1998).
//!
//! A body is a rectangle of `nx x ny` particles at spacing `l0` or a
//! symmetric wedge of two walls (see [`Shape`]), rotated by an angle, stored
//! as a contiguous run of particle indices. Its particles go
//! through the fluid steps like fluid particles; afterwards the body is made
//! rigid again: translation `T` (13), angular velocity (14) about the centre
//! `r_g` (16) with `I = sum |q_i|^2` (17), and the particle velocities reset
//! to `u_i = T + omega x q_i` (18). Positions are rebuilt from the body's
//! reference point and angle and each particle's fixed offset, so pair
//! distances are restored exactly every step (to f32 rounding). A
//! rectangle's reference point is its centroid; a wedge's is its keel, so
//! (13)-(18) still act about the centroid and the keel is placed behind it.
//!
//! In 2-D the paper's `R = (1/I) sum u_i x q_i` and `u_i = T + q_i x R`
//! are the z-rotation `omega = -R = (1/I) sum q_i x u_i` and
//! `u_i = T + omega e_z x q_i`.

pub use crate::particles::Kinematics;

/// How a body moves.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Motion {
    /// Moves under gravity and the fluid's pressure; `density` in kg/m^3
    /// (the block of section 4.1).
    Free {
        /// Body density (kg/m^3).
        density: f32,
    },
    /// Keeps a prescribed velocity and its orientation (the plate of
    /// section 4.2). Its particles are PPE unknowns like wall particles.
    Forced {
        /// Velocity x (m/s).
        vx: f32,
        /// Velocity y (m/s).
        vy: f32,
    },
}

/// The layout of a body's particles in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Shape {
    /// An `nx x ny` lattice centred on the reference point: particle
    /// `k = ky nx + kx` at `((kx - (nx-1)/2) l0, (ky - (ny-1)/2) l0)`.
    Rectangle,
    /// A symmetric 2-D wedge, keel down, for the water-entry benchmark: two
    /// walls meeting at the keel, each at `deadrise` (rad, in `(0, pi/2)`)
    /// above the body's x axis. The reference point is the keel apex on
    /// the outer surface. `nx` particles along each face per layer, `ny`
    /// layers across the wall, `2 nx ny` in all.
    ///
    /// Each particle stands for an `l0 x l0` cell whose outer edge lies on
    /// the face: with `t = (cos b, sin b)` up the right face and `nu = (-sin
    /// b, cos b)` its inward normal, particle `(n, i)` of the right face
    /// (layer `n`, `i` along it) is at `s t + (n + 1/2) l0 nu`, `s = (i +
    /// 1/2) l0 + (n + 1/2) l0 tan b`, which is `x = (i + 1/2) l0 cos b`, `y =
    /// (i + 1/2) l0 sin b + (n + 1/2) l0 / cos b`. The shift along the face
    /// puts every layer's first cell against the bisector, so the two walls
    /// tile the keel without overlap: the closest pair across it is `l0 cos
    /// b` apart (a plain lattice per face, `s = (i + 1/2) l0`, would put the
    /// inner layers' first particles across the bisector, among the other
    /// face's). The left face is the mirror image (`x -> -x`).
    ///
    /// Index order: the right face first, `k = n nx + i`, then the left,
    /// `k = nx ny + n nx + i`. The outer surface rows (`n = 0`, in contact
    /// with the water) are `0..nx` (right) and `nx ny..nx ny + nx` (left),
    /// the same `i` mirror pairs, in order from the keel to the chine.
    Wedge {
        /// Angle between each face and the body's x axis (rad).
        deadrise: f32,
    },
}

/// A rigid body to add.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodySpec {
    /// Reference point x (m): the centre of a rectangle, the keel apex of
    /// a wedge.
    pub cx: f32,
    /// Reference point y (m).
    pub cy: f32,
    /// Particles along the body's own x axis (a rectangle), along each
    /// face per layer (a wedge).
    pub nx: u16,
    /// Particles along the body's own y axis (a rectangle), layers across
    /// the wall (a wedge).
    pub ny: u16,
    /// Rotation of the body's x axis from the global x axis (rad,
    /// counter-clockwise).
    pub angle: f32,
    /// Free or forced.
    pub motion: Motion,
    /// Rectangle or wedge.
    pub shape: Shape,
}

impl BodySpec {
    /// A rectangle of `nx x ny` particles centred at `(cx, cy)` (m), its x
    /// axis turned by `angle` (rad, counter-clockwise), moving as `motion`.
    pub fn rectangle(cx: f32, cy: f32, (nx, ny): (u16, u16), angle: f32, motion: Motion) -> Self {
        let shape = Shape::Rectangle;
        BodySpec {
            cx,
            cy,
            nx,
            ny,
            angle,
            motion,
            shape,
        }
    }

    /// Particles the body has (`nx ny` for a rectangle, `2 nx ny` for a
    /// wedge), in u64 so that it cannot overflow on a 32-bit target.
    pub fn particle_count(&self) -> u64 {
        let n = self.nx as u64 * self.ny as u64;
        match self.shape {
            Shape::Rectangle => n,
            Shape::Wedge { .. } => 2 * n,
        }
    }
}

/// A body's offsets with the trigonometry evaluated once, for the loops
/// over its particles ([`Body::place`] runs every step).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Layout {
    Rectangle {
        nx: usize,
        hx: f32,
        hy: f32,
    },
    Wedge {
        nx: usize,
        face: usize,
        cos: f32,
        sin: f32,
    },
}

impl Layout {
    fn of(spec: &BodySpec) -> Layout {
        // `nx = 0` (a spec never accepted by `add_body`): one column.
        let nx = (spec.nx as usize).max(1);
        match spec.shape {
            Shape::Rectangle => Layout::Rectangle {
                nx,
                hx: (spec.nx as f32 - 1.0) * 0.5,
                hy: (spec.ny as f32 - 1.0) * 0.5,
            },
            Shape::Wedge { deadrise } => Layout::Wedge {
                nx,
                face: nx * spec.ny as usize,
                cos: crate::math::cosf(deadrise),
                sin: crate::math::sinf(deadrise),
            },
        }
    }

    /// Offset of particle `k` from the reference point in the body frame.
    #[inline]
    pub(crate) fn offset(&self, k: usize, l0: f32) -> (f32, f32) {
        match *self {
            Layout::Rectangle { nx, hx, hy } => {
                let kx = (k % nx) as f32;
                let ky = (k / nx) as f32;
                ((kx - hx) * l0, (ky - hy) * l0)
            }
            Layout::Wedge { nx, face, cos, sin } => {
                let (left, j) = if k >= face && face > 0 {
                    (true, k - face)
                } else {
                    (false, k)
                };
                let i = (j % nx) as f32 + 0.5;
                let n = (j / nx) as f32 + 0.5;
                // s t + (n + 1/2) l0 nu, s = (i + 1/2) l0 + (n + 1/2) l0 tan b,
                // expanded (tan b sin b + cos b = 1 / cos b).
                let x = i * l0 * cos;
                let y = i * l0 * sin + n * l0 / cos;
                (if left { -x } else { x }, y)
            }
        }
    }
}

/// State of a body.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Body {
    /// What it was built from.
    pub spec: BodySpec,
    /// First particle index.
    pub start: usize,
    /// Number of particles ([`BodySpec::particle_count`]).
    pub count: usize,
    /// Reference point x (m): the centre of a rectangle (its centroid), the
    /// keel apex of a wedge.
    pub cx: f32,
    /// Reference point y (m).
    pub cy: f32,
    /// Angle (rad).
    pub angle: f32,
    /// Velocity of the reference point, x (m/s).
    pub vx: f32,
    /// Velocity of the reference point, y (m/s).
    pub vy: f32,
    /// Angular velocity (rad/s, counter-clockwise).
    pub omega: f32,
    /// Pressure force of the fluid (and walls) on the body in the last
    /// step, x (N per metre of depth): `-l0^2 sum <grad P>` (4) over its
    /// particles.
    pub fx: f32,
    /// The same, y (N/m).
    pub fy: f32,
}

impl Body {
    /// Offset of the body's `k`-th particle from the reference point in the
    /// body frame (m), see [`Shape`]: lattice offsets `((kx - (nx-1)/2) l0,
    /// (ky - (ny-1)/2) l0)` for a rectangle.
    #[inline]
    pub fn local(&self, k: usize, l0: f32) -> (f32, f32) {
        self.layout().offset(k, l0)
    }

    /// The offsets' layout, trigonometry evaluated.
    pub(crate) fn layout(&self) -> Layout {
        Layout::of(&self.spec)
    }

    /// Mean of the particles' offsets in the body frame (m, f64): the
    /// centroid `r_g` of (16) relative to the reference point. Exactly 0 for
    /// a rectangle (its lattice is centred); a wedge's lies above the keel.
    pub fn centroid_local(&self, l0: f32) -> (f64, f64) {
        if matches!(self.spec.shape, Shape::Rectangle) || self.count == 0 {
            return (0.0, 0.0);
        }
        let layout = self.layout();
        let (mut sx, mut sy) = (0.0f64, 0.0f64);
        for k in 0..self.count {
            let (qx, qy) = layout.offset(k, l0);
            sx += qx as f64;
            sy += qy as f64;
        }
        (sx / self.count as f64, sy / self.count as f64)
    }

    /// The centroid's offset from the reference point in the global frame
    /// at the body's angle (m, f64); `(0, 0)` for a rectangle.
    fn centroid_offset(&self, l0: f32) -> (f64, f64) {
        if matches!(self.spec.shape, Shape::Rectangle) {
            return (0.0, 0.0);
        }
        let (qx, qy) = self.centroid_local(l0);
        let c = crate::math::cosf(self.angle) as f64;
        let s = crate::math::sinf(self.angle) as f64;
        (c * qx - s * qy, s * qx + c * qy)
    }

    /// Position and velocity of the centroid `r_g` (16), `(x, y, u, v)` (m,
    /// m/s, f64): the reference point's for a rectangle, `r + R q_g` and
    /// `u + omega e_z x R q_g` otherwise (for the energy budget).
    pub fn centroid_state(&self, l0: f32) -> (f64, f64, f64, f64) {
        let (ox, oy) = self.centroid_offset(l0);
        let w = self.omega as f64;
        (
            self.cx as f64 + ox,
            self.cy as f64 + oy,
            self.vx as f64 - w * oy,
            self.vy as f64 + w * ox,
        )
    }

    /// Whether the body is free (moves under forces).
    pub fn is_free(&self) -> bool {
        matches!(self.spec.motion, Motion::Free { .. })
    }

    /// Density of the body's particles in the PPE and the correction (10):
    /// its own density when free, the water's (`rho`) when forced.
    pub fn density(&self, rho: f32) -> f32 {
        match self.spec.motion {
            Motion::Free { density } => density,
            Motion::Forced { .. } => rho,
        }
    }

    /// Whether `k` holds the body's particles.
    fn fits(&self, k: &Kinematics<'_>) -> bool {
        k.len() >= self.start.saturating_add(self.count)
    }

    /// Writes the particles' positions and velocities from the body state
    /// (nothing when `k` does not hold the body's particles).
    pub fn place(&self, l0: f32, k: &mut Kinematics<'_>) {
        if !self.fits(k) {
            return;
        }
        let Kinematics { x, y, u, v } = k;
        let c = crate::math::cosf(self.angle);
        let s = crate::math::sinf(self.angle);
        let layout = self.layout();
        for k in 0..self.count {
            let (qx, qy) = layout.offset(k, l0);
            let rx = c * qx - s * qy;
            let ry = s * qx + c * qy;
            let i = self.start + k;
            x[i] = self.cx + rx;
            y[i] = self.cy + ry;
            u[i] = self.vx - self.omega * ry;
            v[i] = self.vy + self.omega * rx;
        }
    }

    /// Makes a free body rigid again after a fluid step, eqs. (13)-(17), then
    /// rebuilds its particles (18). `dt` advances the angle by `omega dt`.
    /// Nothing happens when `k` does not hold the body's particles.
    pub fn project(&mut self, l0: f32, dt: f32, k: &mut Kinematics<'_>) {
        // Summed in f64, positions relative to the last centre and
        // velocities relative to the mean: the body sits far from the
        // origin and moves as a whole, so f32 sums of absolute values
        // would round the lattice's symmetry away and turn that rounding
        // into spin (a free, neutral body has nothing to stop it).
        if !self.fits(k) {
            return;
        }
        let (x, y, u, v) = (&*k.x, &*k.y, &*k.u, &*k.v);
        let n = self.count as f64;
        let r = self.start..self.start + self.count;
        let (ox, oy) = (self.cx as f64, self.cy as f64);
        // (13) and (16).
        let (mut tx, mut ty, mut gx, mut gy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for i in r.clone() {
            tx += u[i] as f64;
            ty += v[i] as f64;
            gx += x[i] as f64 - ox;
            gy += y[i] as f64 - oy;
        }
        tx /= n;
        ty /= n;
        gx /= n;
        gy /= n;
        // (15), (17) and (14), with q_i about the new centre.
        let (mut inertia, mut l) = (0.0f64, 0.0f64);
        for i in r {
            let qx = x[i] as f64 - ox - gx;
            let qy = y[i] as f64 - oy - gy;
            inertia += qx * qx + qy * qy;
            l += qx * (v[i] as f64 - ty) - qy * (u[i] as f64 - tx);
        }
        let omega = if inertia > 0.0 {
            (l / inertia) as f32
        } else {
            0.0
        };
        if matches!(self.spec.shape, Shape::Rectangle) {
            let (tx, ty) = (tx as f32, ty as f32);
            let (gx, gy) = ((ox + gx) as f32, (oy + gy) as f32);
            self.cx = gx;
            self.cy = gy;
            self.vx = tx;
            self.vy = ty;
            self.omega = omega;
            self.angle += omega * dt;
        } else {
            // The reference point is not the centroid: turn the centroid's
            // offset to the new angle and put the reference point (and its
            // velocity `T + omega e_z x (r - r_g)`) behind it, so that (18)
            // holds about `r_g`.
            self.omega = omega;
            self.angle += omega * dt;
            let (rx, ry) = self.centroid_offset(l0);
            let w = omega as f64;
            self.cx = (ox + gx - rx) as f32;
            self.cy = (oy + gy - ry) as f32;
            self.vx = (tx + w * ry) as f32;
            self.vy = (ty - w * rx) as f32;
        }
        self.place(l0, k);
    }

    /// Advances a forced body by `dt` along its prescribed velocity (its
    /// particles are not written when `k` does not hold them).
    pub fn advance_forced(&mut self, l0: f32, dt: f32, k: &mut Kinematics<'_>) {
        if let Motion::Forced { vx, vy } = self.spec.motion {
            self.vx = vx;
            self.vy = vy;
            self.omega = 0.0;
            self.cx += vx * dt;
            self.cy += vy * dt;
        }
        self.place(l0, k);
    }
}
