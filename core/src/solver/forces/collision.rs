//! The collision model ([`crate::config::Collision`]) at `r*`.

use super::*;
use crate::config::Collision;

impl<const N: usize, const M: usize> Explicit<N, M> for Collision {
    /// Collides the pairs closer than `distance l0` and rebins if any moved.
    fn apply(&self, s: &mut Solver<N, M>, dt: f32) -> Result<(), Error> {
        if s.collide(dt, self.distance * s.cfg.kernel.l0, self.restitution) {
            s.rebin()?;
        }
        Ok(())
    }
}

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Collision model: for each moving particle, every approaching pair
    /// closer than `dist` loses `(1 + e)` times its normal relative velocity,
    /// shared by mass (walls, dummies and forced bodies are immovable). New
    /// velocities are computed from the old ones for all particles first, so
    /// the result does not depend on the pair order. Returns whether any
    /// particle was changed.
    fn collide(&mut self, dt: f32, dist: f32, e: f32) -> bool {
        let len = self.parts.len;
        let mut any = false;
        let d = self.densities();
        // The new velocities, in the work's field.
        let new = self.work.field();
        let (p, bodies) = (&self.parts, &self.bodies);
        for i in 0..len {
            new.x[i] = p.u[i];
            new.y[i] = p.v[i];
            if !p.active(i) || !moves_freely(p, bodies, i) {
                continue;
            }
            let mi = d.of(p.kind[i], p.body[i]);
            let (ui, vi) = (p.u[i], p.v[i]);
            let (mut nu, mut nv) = (ui, vi);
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
                        let share = if moves_freely(p, bodies, j) {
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
            new.x[i] = nu;
            new.y[i] = nv;
        }
        if any {
            let m = self.particle_mass(self.cfg.physics.rho);
            let new = self.work.field();
            let p = &mut self.parts;
            let mut de = 0.0f64;
            for i in 0..len {
                let (nu, nv) = (new.x[i], new.y[i]);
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
}
