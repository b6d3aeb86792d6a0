//! Particle shifting ([`crate::config::Shifting`]) after the correction.

use super::*;
use crate::config::Shifting;

impl<const N: usize, const M: usize> Explicit<N, M> for Shifting {
    fn apply(&self, s: &mut Solver<N, M>, _dt: f32) -> Result<(), Error> {
        s.shift(self.coefficient)
    }
}

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Particle shifting (see [`crate::config::Shifting`]), at the corrected
    /// positions `r^{n+1}`.
    fn shift(&mut self, coefficient: f32) -> Result<(), Error> {
        self.rebin()?;
        let cfg = self.cfg;
        let l0 = cfg.kernel.l0;
        let re = cfg.kernel.re_small * l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let k = coefficient * l0 * l0 / n0;
        let r2min = (re * crate::kernel::R_MIN_FRACTION) * (re * crate::kernel::R_MIN_FRACTION);
        // Particles whose neighbourhood holds a surface particle shift along
        // the surface only (`near` marks them: 1 near the surface); each
        // particle's shift into the work's field.
        let (shift, near) = self.work.field_and_scalar();
        for i in 0..len {
            near[i] = 0.0;
        }
        for i in 0..len {
            let p = &self.parts;
            if p.flags[i] & SURFACE != 0 {
                near[i] = 1.0;
                self.grid
                    .for_each_neighbour(&p.x, &p.y, i, re, |j, _, _, _| near[j] = 1.0);
            }
        }
        for i in 0..len {
            shift.x[i] = 0.0;
            shift.y[i] = 0.0;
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
            if near[i] != 0.0 {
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
            shift.x[i] = sx;
            shift.y[i] = sy;
        }
        let m = self.particle_mass(cfg.physics.rho);
        let mut de = 0.0f64;
        let shift = self.work.field();
        let p = &mut self.parts;
        for i in 0..len {
            let (sx, sy) = (shift.x[i], shift.y[i]);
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
