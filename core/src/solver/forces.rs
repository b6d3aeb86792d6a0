//! The explicit forces: viscosity, the collision model and particle shifting.

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Viscous term `nu <lap u>` (6) with the small radius, added to fluid
    /// velocities (walls at rest give no slip).
    pub(super) fn viscosity(&mut self, dt: f32) {
        let cfg = self.cfg;
        let re = cfg.kernel.re_small * cfg.kernel.l0;
        let lambda = self.small.lambda * cfg.kernel.l0 * cfg.kernel.l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let include =
            |j: usize| self.parts.flags[j] & ACTIVE != 0 && self.parts.kind[j].in_pressure_terms();
        for i in 0..len {
            let p = &self.parts;
            if !(p.active(i) && p.kind[i] == Kind::Fluid) {
                self.work.r[i] = 0.0;
                self.work.q[i] = 0.0;
                continue;
            }
            self.work.r[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.u, i, re, n0, lambda, include);
            self.work.q[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.v, i, re, n0, lambda, include);
        }
        for i in 0..len {
            self.parts.u[i] += dt * cfg.physics.nu * self.work.r[i];
            self.parts.v[i] += dt * cfg.physics.nu * self.work.q[i];
        }
    }

    /// Collision model: for each moving particle, every approaching pair
    /// closer than `dist` loses `(1 + e)` times its normal relative velocity,
    /// shared by mass (walls, dummies and forced bodies are immovable). New
    /// velocities are computed from the old ones for all particles first, so
    /// the result does not depend on the pair order. Returns whether any
    /// particle was changed.
    pub(super) fn collide(&mut self, dt: f32, dist: f32, e: f32) -> bool {
        let len = self.parts.len;
        let mut any = false;
        let d = self.densities();
        for i in 0..len {
            let p = &self.parts;
            self.work.r[i] = p.u[i];
            self.work.q[i] = p.v[i];
            if !p.active(i) || !self.moves_freely(i) {
                continue;
            }
            let mi = d.of(p.kind[i], p.body[i]);
            let (ui, vi) = (p.u[i], p.v[i]);
            let (mut nu, mut nv) = (ui, vi);
            let this = &*self;
            self.grid
                .for_each_neighbour(&p.x, &p.y, i, dist, |j, dx, dy, r2| {
                    if p.flags[j] & ACTIVE == 0 || r2 <= 0.0 {
                        return;
                    }
                    // Two particles of one body never collide with each other.
                    if p.kind[i] == Kind::Rigid
                        && p.kind[j] == Kind::Rigid
                        && p.body[i] == p.body[j]
                    {
                        return;
                    }
                    let r = sqrtf(r2);
                    let (ex, ey) = (dx / r, dy / r);
                    let vn = (ui - p.u[j]) * ex + (vi - p.v[j]) * ey;
                    if vn > 0.0 {
                        let share = if this.moves_freely(j) {
                            let mj = d.of(p.kind[j], p.body[j]);
                            mj / (mi + mj)
                        } else {
                            1.0
                        };
                        let k = (1.0 + e) * share * vn;
                        nu -= k * ex;
                        nv -= k * ey;
                    }
                });
            if nu != ui || nv != vi {
                any = true;
            }
            self.work.r[i] = nu;
            self.work.q[i] = nv;
        }
        if any {
            let m = self.particle_mass(self.cfg.physics.rho);
            let p = &mut self.parts;
            let mut de = 0.0f64;
            for i in 0..len {
                let (nu, nv) = (self.work.r[i], self.work.q[i]);
                if nu != p.u[i] || nv != p.v[i] {
                    if p.kind[i] == Kind::Fluid {
                        de += ke2(nu, nv) - ke2(p.u[i], p.v[i]);
                    }
                    p.x[i] += dt * (nu - p.u[i]);
                    p.y[i] += dt * (nv - p.v[i]);
                    p.u[i] = nu;
                    p.v[i] = nv;
                }
            }
            self.work_done.collision += 0.5 * m * de;
        }
        any
    }

    /// Particle shifting (see [`crate::config::Shifting`]), at the corrected
    /// positions `r^{n+1}`.
    pub(super) fn shift(&mut self, coefficient: f32) -> Result<(), Error> {
        self.rebin()?;
        let cfg = self.cfg;
        let l0 = cfg.kernel.l0;
        let re = cfg.kernel.re_small * l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let k = coefficient * l0 * l0 / n0;
        let r2min = (re * crate::kernel::R_MIN_FRACTION) * (re * crate::kernel::R_MIN_FRACTION);
        // Particles whose neighbourhood holds a surface particle shift along
        // the surface only (`d` marks them: 1 near the surface).
        for i in 0..len {
            self.work.d[i] = 0.0;
        }
        for i in 0..len {
            let p = &self.parts;
            if p.flags[i] & SURFACE != 0 {
                self.work.d[i] = 1.0;
                let d = &mut self.work.d;
                self.grid
                    .for_each_neighbour(&p.x, &p.y, i, re, |j, _, _, _| d[j] = 1.0);
            }
        }
        for i in 0..len {
            self.work.r[i] = 0.0;
            self.work.q[i] = 0.0;
            let p = &self.parts;
            if !(p.active(i) && p.kind[i] == Kind::Fluid) {
                continue;
            }
            let (mut gx, mut gy) = (0.0f32, 0.0f32);
            self.grid
                .for_each_neighbour(&p.x, &p.y, i, re, |j, dx, dy, r2| {
                    if p.flags[j] & ACTIVE == 0 {
                        return;
                    }
                    let r2c = if r2 < r2min { r2min } else { r2 };
                    let f = re / (r2c * sqrtf(r2c));
                    gx += f * dx;
                    gy += f * dy;
                });
            let (mut sx, mut sy) = (-k * gx, -k * gy);
            if self.work.d[i] != 0.0 {
                let g2 = gx * gx + gy * gy;
                if g2 > 0.0 {
                    let a = (sx * gx + sy * gy) / g2;
                    sx -= a * gx;
                    sy -= a * gy;
                }
            }
            // At most a tenth of a spacing per step.
            let s2 = sx * sx + sy * sy;
            let lim = 0.1 * l0;
            if s2 > lim * lim {
                let f = lim / sqrtf(s2);
                sx *= f;
                sy *= f;
            }
            self.work.r[i] = sx;
            self.work.q[i] = sy;
        }
        let m = self.particle_mass(cfg.physics.rho);
        let mut de = 0.0f64;
        let p = &mut self.parts;
        for i in 0..len {
            let (sx, sy) = (self.work.r[i], self.work.q[i]);
            if sx != 0.0 || sy != 0.0 {
                de -= (cfg.physics.gx * sx + cfg.physics.gy * sy) as f64;
                p.x[i] += sx;
                p.y[i] += sy;
            }
        }
        self.work_done.shifting += m * de;
        Ok(())
    }
}
