//! Rigid bodies, eqs. (13)-(18) (Koshizuka et al. 1998).
//!
//! A body is a rectangle of `nx x ny` particles at spacing `l0`, rotated by an
//! angle, stored as a contiguous run of particle indices. Its particles go
//! through the fluid steps like fluid particles; afterwards the body is made
//! rigid again: translation `T` (13), angular velocity (14) about the centre
//! `r_g` (16) with `I = sum |q_i|^2` (17), and the particle velocities reset
//! to `u_i = T + omega x q_i` (18). Positions are rebuilt from the body's
//! centre and angle and each particle's fixed lattice offset, so pair
//! distances are restored exactly every step (to f32 rounding).
//!
//! In 2-D the paper's `R = (1/I) sum u_i x q_i` and `u_i = T + q_i x R`
//! are the z-rotation `omega = -R = (1/I) sum q_i x u_i` and
//! `u_i = T + omega e_z x q_i`.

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

/// A rectangular rigid body to add.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodySpec {
    /// Centre x (m).
    pub cx: f32,
    /// Centre y (m).
    pub cy: f32,
    /// Particles along the body's own x axis.
    pub nx: u16,
    /// Particles along the body's own y axis.
    pub ny: u16,
    /// Rotation of the body's x axis from the global x axis (rad,
    /// counter-clockwise).
    pub angle: f32,
    /// Free or forced.
    pub motion: Motion,
}

/// State of a body.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Body {
    /// What it was built from.
    pub spec: BodySpec,
    /// First particle index.
    pub start: usize,
    /// Number of particles (`nx * ny`).
    pub count: usize,
    /// Centre x (m).
    pub cx: f32,
    /// Centre y (m).
    pub cy: f32,
    /// Angle (rad).
    pub angle: f32,
    /// Velocity of the centre, x (m/s).
    pub vx: f32,
    /// Velocity of the centre, y (m/s).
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
    /// Offset of the body's `k`-th particle from the centre in the body frame
    /// (m): lattice offsets `((kx - (nx-1)/2) l0, (ky - (ny-1)/2) l0)`.
    #[inline]
    pub fn local(&self, k: usize, l0: f32) -> (f32, f32) {
        // `nx = 0` (a spec never accepted by `add_body`): one column.
        let nx = (self.spec.nx as usize).max(1);
        let kx = (k % nx) as f32;
        let ky = (k / nx) as f32;
        let hx = (self.spec.nx as f32 - 1.0) * 0.5;
        let hy = (self.spec.ny as f32 - 1.0) * 0.5;
        ((kx - hx) * l0, (ky - hy) * l0)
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

    /// Whether `x, y, u, v` hold the body's particles.
    fn fits(&self, x: &[f32], y: &[f32], u: &[f32], v: &[f32]) -> bool {
        let end = self.start.saturating_add(self.count);
        x.len().min(y.len()).min(u.len()).min(v.len()) >= end
    }

    /// Writes the particles' positions and velocities from the body state
    /// (nothing when the slices do not hold the body's particles).
    pub fn place(&self, l0: f32, x: &mut [f32], y: &mut [f32], u: &mut [f32], v: &mut [f32]) {
        if !self.fits(x, y, u, v) {
            return;
        }
        let c = crate::math::cosf(self.angle);
        let s = crate::math::sinf(self.angle);
        for k in 0..self.count {
            let (qx, qy) = self.local(k, l0);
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
    /// Nothing happens when the slices do not hold the body's particles.
    pub fn project(
        &mut self,
        l0: f32,
        dt: f32,
        x: &mut [f32],
        y: &mut [f32],
        u: &mut [f32],
        v: &mut [f32],
    ) {
        // Summed in f64, positions relative to the last centre and
        // velocities relative to the mean: the body sits far from the
        // origin and moves as a whole, so f32 sums of absolute values
        // would round the lattice's symmetry away and turn that rounding
        // into spin (a free, neutral body has nothing to stop it).
        if !self.fits(x, y, u, v) {
            return;
        }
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
        let (tx, ty) = (tx as f32, ty as f32);
        let (gx, gy) = ((ox + gx) as f32, (oy + gy) as f32);
        self.cx = gx;
        self.cy = gy;
        self.vx = tx;
        self.vy = ty;
        self.omega = omega;
        self.angle += omega * dt;
        self.place(l0, x, y, u, v);
    }

    /// Advances a forced body by `dt` along its prescribed velocity (its
    /// particles are not written when the slices do not hold them).
    pub fn advance_forced(
        &mut self,
        l0: f32,
        dt: f32,
        x: &mut [f32],
        y: &mut [f32],
        u: &mut [f32],
        v: &mut [f32],
    ) {
        if let Motion::Forced { vx, vy } = self.spec.motion {
            self.vx = vx;
            self.vy = vy;
            self.omega = 0.0;
            self.cx += vx * dt;
            self.cy += vy * dt;
        }
        self.place(l0, x, y, u, v);
    }
}
