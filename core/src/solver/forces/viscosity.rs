//! Viscosity: `nu <lap u>` (6) in the explicit part (8).

use super::*;

/// The viscous term with the kinematic viscosity `nu` (m^2/s), `nu > 0`.
pub(in crate::solver) struct Viscosity {
    /// Kinematic viscosity (m^2/s).
    pub nu: f32,
}

impl<const N: usize, const M: usize> Explicit<N, M> for Viscosity {
    fn apply(&self, s: &mut Solver<N, M>, dt: f32) -> Result<(), Error> {
        s.rebin()?;
        s.viscosity(dt, self.nu);
        Ok(())
    }
}

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Viscous term `nu <lap u>` (6) with the small radius, added to fluid
    /// velocities (walls at rest give no slip); the work's field holds
    /// `(<lap u>, <lap v>)` until it is added.
    fn viscosity(&mut self, dt: f32, nu: f32) {
        let cfg = self.cfg;
        let re = cfg.kernel.re_small * cfg.kernel.l0;
        let lambda = self.small.lambda * cfg.kernel.l0 * cfg.kernel.l0;
        let n0 = self.small.n0;
        let len = self.parts.len;
        let include =
            |j: usize| self.parts.flags[j] & ACTIVE != 0 && self.parts.kind[j].in_pressure_terms();
        let lap = self.work.field();
        for i in 0..len {
            let p = &self.parts;
            if !(p.active(i) && p.kind[i] == Kind::Fluid) {
                lap.x[i] = 0.0;
                lap.y[i] = 0.0;
                continue;
            }
            lap.x[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.u, i, re, n0, lambda, include);
            lap.y[i] =
                operators::laplacian(&self.grid, &p.x, &p.y, &p.v, i, re, n0, lambda, include);
        }
        for i in 0..len {
            self.parts.u[i] += dt * nu * lap.x[i];
            self.parts.v[i] += dt * nu * lap.y[i];
        }
    }
}
