//! The energy budget and the digests of the state.

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Mass of a particle of density `rho` per metre of depth (kg/m).
    pub(super) fn particle_mass(&self, rho: f32) -> f64 {
        let l0 = self.cfg.kernel.l0 as f64;
        rho as f64 * l0 * l0
    }

    /// The energy budget now (see [`crate::energy`]).
    pub fn energy(&self) -> Energy {
        let cfg = &self.cfg;
        let (gx, gy) = (cfg.physics.gx as f64, cfg.physics.gy as f64);
        let m = self.particle_mass(cfg.physics.rho);
        let p = &self.parts;
        let (mut k, mut u) = (0.0f64, 0.0f64);
        for i in 0..p.len {
            if p.active(i) && p.kind[i] == Kind::Fluid {
                k += ke2(p.u[i], p.v[i]);
                u -= gx * p.x[i] as f64 + gy * p.y[i] as f64;
            }
        }
        let (mut bk, mut bu) = (0.0f64, 0.0f64);
        for b in self.bodies.iter() {
            if let crate::rigid::Motion::Free { density } = b.spec.motion {
                let mp = self.particle_mass(density);
                let mass = mp * b.count as f64;
                let mut i2 = 0.0f64;
                if matches!(b.spec.shape, Shape::Rectangle) {
                    // The reference point is the centroid.
                    for q in 0..b.count {
                        let (qx, qy) = b.local(q, cfg.kernel.l0);
                        i2 += qx as f64 * qx as f64 + qy as f64 * qy as f64;
                    }
                    bk += 0.5 * mass * ke2(b.vx, b.vy)
                        + 0.5 * mp * i2 * (b.omega as f64 * b.omega as f64);
                    bu -= mass * (gx * b.cx as f64 + gy * b.cy as f64);
                } else {
                    // About the centroid (16), (17).
                    let (qgx, qgy) = b.centroid_local(cfg.kernel.l0);
                    let layout = b.layout();
                    for q in 0..b.count {
                        let (qx, qy) = layout.offset(q, cfg.kernel.l0);
                        let (dx, dy) = (qx as f64 - qgx, qy as f64 - qgy);
                        i2 += dx * dx + dy * dy;
                    }
                    let (px, py, vx, vy) = b.centroid_state(cfg.kernel.l0);
                    bk += 0.5 * mass * (vx * vx + vy * vy)
                        + 0.5 * mp * i2 * (b.omega as f64 * b.omega as f64);
                    bu -= mass * (gx * px + gy * py);
                }
            }
        }
        Energy {
            fluid_kinetic: 0.5 * m * k,
            fluid_potential: m * u,
            bodies_kinetic: bk,
            bodies_potential: bu,
            work: self.work_done,
        }
    }

    /// Number density (5) of particle `i` at the current positions, in any
    /// [`Scalar`] (e.g. [`crate::scalar::Fix`] for FPU-less targets), with
    /// radius `re_l0` (in `l0`). Call [`Solver::rebin`] first.
    pub fn number_density_in<S: Scalar>(&self, i: usize, re_l0: f32) -> Result<S, Error> {
        self.check_configured()?;
        let binned = i < self.parts.len && self.grid.cell_of(i) != NO_CELL;
        require(binned, Param::Particle, "past the end or not binned")?;
        let ok = re_l0 > 0.0 && re_l0 * self.cfg.kernel.l0 <= 2.0 * self.grid.cell_size();
        require(ok, Param::Re, "must be in (0, 2 cell sizes]")?;
        let p = &self.parts;
        Ok(operators::number_density_in::<S, N>(
            &self.grid,
            &p.x,
            &p.y,
            i,
            self.cfg.kernel.l0,
            re_l0,
            |j| p.flags[j] & ACTIVE != 0,
        ))
    }

    /// Digests of the state, field by field.
    pub fn field_digests(&self) -> FieldDigests {
        let p = &self.parts;
        let n = p.len;
        let mut hf = Fnv64::new();
        for i in 0..n {
            hf.bytes(&[p.kind[i] as u8, p.body[i], p.flags[i] & (ACTIVE | SURFACE)]);
        }
        let f32s = |a: &[f32]| {
            let mut h = Fnv64::new();
            for v in &a[..n] {
                h.f32(*v);
            }
            h.finish()
        };
        let mut hb = Fnv64::new();
        hb.u32(self.steps);
        hb.f32(self.time);
        hb.u32(self.out_count);
        for b in self.bodies.iter() {
            for v in [b.cx, b.cy, b.angle, b.vx, b.vy, b.omega] {
                hb.f32(v);
            }
        }
        for g in self.gauges.iter() {
            hb.f32(g.max);
            hb.f32(g.t_max);
        }
        FieldDigests {
            flags: hf.finish(),
            x: f32s(&p.x),
            y: f32s(&p.y),
            u: f32s(&p.u),
            v: f32s(&p.v),
            p: f32s(&p.p),
            bodies: hb.finish(),
        }
    }

    /// One 64-bit digest of the whole state.
    pub fn digest(&self) -> u64 {
        self.field_digests().combined()
    }
}
