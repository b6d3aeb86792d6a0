//! The pressure: number density and free surface (5), (19), the pressure
//! Poisson equation (9) assembled and solved, and the correction (10)-(12).

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Phase 4, the number density `n*` (5), the divergence of `u*` for the
    /// divergence and mixed sources, and the free surface (19). Returns the
    /// number of surface particles.
    pub(super) fn density_and_surface(&mut self) -> (u32, u32) {
        let cfg = self.cfg;
        let len = self.parts.len;
        let l0 = cfg.kernel.l0;
        let re_s = cfg.kernel.re_small * l0;
        let threshold = cfg.surface.beta * self.small.n0;
        let mixed = matches!(cfg.pressure.source, crate::config::Source::Mixed { .. });
        let divergence = matches!(
            cfg.pressure.source,
            crate::config::Source::Divergence { .. }
        );
        // Each particle's number density, divergence and surface test, into
        // `n` and the work's `div_u` (for the assembly) and `test` (nonzero
        // on the surface): independent per particle, so the halves of the
        // particles may run on two threads (see `par`); the flags follow in
        // order.
        let parts = &mut self.parts;
        let (grid, small) = (&self.grid, &self.small);
        let Particles {
            x,
            y,
            u,
            v,
            n: nd,
            kind,
            flags,
            ..
        } = parts;
        let (x, y, u, v, kind, flags) = (&x[..], &y[..], &u[..], &v[..], &kind[..], &flags[..]);
        let scratch = self.work.sources();
        let outputs = (
            &mut nd[..len],
            &mut scratch.div_u[..len],
            &mut scratch.test[..len],
        );
        // In the last matrix's pieces: its rows' work, like this loop's,
        // follows the neighbours.
        let cuts = self.a.work_cuts(len);
        crate::par::chunked(outputs, &cuts, |rows, _, (n_out, q_out, s_out)| {
            let active = |j: usize| flags[j] & ACTIVE != 0;
            for (o, i) in rows.enumerate() {
                if !active(i) {
                    // Left as they were (the serial loop's behaviour).
                    continue;
                }
                // The divergence of u* for the mixed and divergence sources.
                // The divergence source uses the gradient's neighbours (no
                // dummies), so that its `D` is the adjoint of the pairwise
                // gradient (see `ppe::Projection`). One pass gives both.
                let (n, div) = if (mixed || divergence) && kind[i] != Kind::Dummy {
                    operators::density_and_divergence(
                        grid,
                        x,
                        y,
                        u,
                        v,
                        i,
                        re_s,
                        small.n0,
                        active,
                        |j| active(j) && (mixed || kind[j].in_pressure_terms()),
                    )
                } else {
                    (operators::number_density(grid, x, y, i, re_s, active), 0.0)
                };
                // 0 off the surface, 1 on it; 2 on it but surrounded (a
                // diagnostic of a surface test that flags the bulk,
                // `ENCLOSED`).
                let candidate =
                    n < threshold && (cfg.surface.wall_surface || kind[i] != Kind::Wall);
                let surrounded = || operators::surrounded(grid, x, y, i, re_s, active);
                let test = match cfg.surface.test {
                    _ if !candidate => 0.0,
                    SurfaceTest::Enclosure => {
                        // A body's particles fill their sectors once the
                        // particle touches the body (one of them within
                        // the first ring), not across an air gap.
                        let r2_touch = (ENCLOSURE_TOUCH * l0) * (ENCLOSURE_TOUCH * l0);
                        let body = |j: usize| active(j) && kind[j] == Kind::Rigid;
                        let touching = operators::sectors(grid, x, y, i, re_s, |j, r2| {
                            body(j) && r2 < r2_touch
                        }) != 0;
                        let mask = operators::sectors(grid, x, y, i, re_s, |j, _| {
                            active(j) && (touching || kind[j] != Kind::Rigid)
                        });
                        if operators::widest_gap(mask) >= ENCLOSURE_GAP {
                            1.0
                        } else {
                            0.0
                        }
                    }
                    SurfaceTest::Distribution { threshold }
                        if !one_sided(grid, x, y, i, re_s, threshold * l0, active) =>
                    {
                        0.0
                    }
                    _ if surrounded() => 2.0,
                    _ => 1.0,
                };
                n_out[o] = n;
                q_out[o] = div;
                s_out[o] = test;
            }
        });
        let p = &mut self.parts;
        let (mut surface, mut enclosed) = (0u32, 0u32);
        for i in 0..len {
            if !p.active(i) {
                continue;
            }
            let mut f = p.flags[i] & !(SURFACE | UNKNOWN | ENCLOSED | CLAMPED);
            if p.kind[i] != Kind::Dummy {
                let test = scratch.test[i];
                if test != 0.0 {
                    f |= SURFACE;
                    surface += 1;
                    if test > 1.0 {
                        f |= ENCLOSED;
                        enclosed += 1;
                    }
                } else {
                    f |= UNKNOWN;
                }
            }
            p.flags[i] = f;
        }
        (surface, enclosed)
    }

    /// Phase 5, the PPE (9) after its assembly ([`Solver::assemble`]):
    /// pressures of the non-unknowns set to 0, the solve, negative pressures
    /// clamped when configured. Returns the unknowns, the solve's report,
    /// whether the projection's coefficients were cached and the operator
    /// products taken.
    #[allow(clippy::type_complexity)]
    pub(super) fn solve_ppe(
        &mut self,
        dt: f32,
    ) -> Result<(u32, ppe::SolveReport, bool, u32, u32), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        let mut unknowns = 0u32;
        for i in 0..len {
            if self.parts.flags[i] & UNKNOWN != 0 {
                unknowns += 1;
            } else {
                self.parts.p[i] = 0.0;
            }
        }
        let (rep, cached, products) = self.solve_pressure(dt)?;
        let mut clamped = 0u32;
        if cfg.pressure.clamp_negative {
            let p = &mut self.parts;
            for (pi, f) in p.p[..len].iter_mut().zip(p.flags[..len].iter_mut()) {
                if *pi < 0.0 {
                    *pi = 0.0;
                    *f |= CLAMPED;
                    clamped += 1;
                }
            }
        }
        Ok((unknowns, rep, cached, products, clamped))
    }

    /// Assembles the PPE (see `mps_core::ppe`). Returns the off-diagonal
    /// entries used.
    pub(super) fn assemble(&mut self, dt: f32) -> Result<u32, Error> {
        let cfg = self.cfg;
        let l0 = cfg.kernel.l0;
        let re = cfg.kernel.re_lap * l0;
        let coef = self.lap_coef();
        let inv_dt2 = 1.0 / (dt * dt);
        let comp = cfg.pressure.compressibility / (dt * dt);
        let store = M > 0;
        let n0s = self.small.n0;
        let (relaxation, density_time) = (
            cfg.pressure.source.relaxation(),
            cfg.pressure.source.density_time(),
        );
        let src = relaxation * inv_dt2;
        let len = self.parts.len;
        let mixed = matches!(cfg.pressure.source, crate::config::Source::Mixed { .. });
        let divergence = matches!(
            cfg.pressure.source,
            crate::config::Source::Divergence { .. }
        );
        let src_div = if density_time > 0.0 {
            1.0 / (self.small.strain * density_time * dt)
        } else {
            relaxation * inv_dt2 / self.small.strain
        };
        // Densities into scratch, to keep the pair loop cheap.
        let d = self.densities();
        let scratch = self.work.sources();
        for i in 0..len {
            scratch.rho[i] = d.of(self.parts.kind[i], self.parts.body[i]);
        }
        let (p, grid, bodies) = (&self.parts, &self.grid, &self.bodies);
        let (rho, div_u) = (&*scratch.rho, &*scratch.div_u);
        // Rows are independent: `Csr::build` may build its halves on two
        // threads (the same slots, see there).
        self.a.build(len, &mut self.b[..len], |rows, a, b_out| {
            for (o, i) in rows.enumerate() {
                if p.flags[i] & UNKNOWN == 0 {
                    b_out[o] = 0.0;
                    a.end_row(i, 1.0, 1.0)?;
                    continue;
                }
                let rho_i = rho[i];
                let mut sum = 0.0f32;
                let mut dirichlet = 0.0f32;
                let (runs, nr) = grid.runs(grid.cell_of(i), grid.reach(re));
                let (xi, yi) = (p.x[i], p.y[i]);
                let r2max = re * re;
                for &(s, e) in &runs[..nr] {
                    for k in s..e {
                        let j = grid.sorted(k);
                        if j == i {
                            continue;
                        }
                        let fj = p.flags[j];
                        if fj & ACTIVE == 0 || !p.kind[j].in_pressure_terms() {
                            continue;
                        }
                        let dx = p.x[j] - xi;
                        let dy = p.y[j] - yi;
                        let r2 = dx * dx + dy * dy;
                        if !(r2 < r2max) {
                            continue;
                        }
                        let a_ij = ppe::pair_coefficient(coef, r2, re, rho_i, rho[j]);
                        sum += a_ij;
                        if fj & UNKNOWN == 0 {
                            dirichlet += a_ij;
                        } else if store {
                            a.push(j, a_ij)?;
                        }
                    }
                }
                let diag = sum + comp;
                let mut bi = if divergence {
                    // The density term corrects the positions of the
                    // particles that the pressure moves; a wall or a forced
                    // body does not move, and its own number density says
                    // nothing of the fluid.
                    let e = if moves_freely(p, bodies, i) {
                        (p.n[i] - n0s) / n0s
                    } else {
                        0.0
                    };
                    src_div * e - div_u[i] / dt + comp * p.p[i]
                } else {
                    src * (p.n[i] - n0s) / n0s
                };
                if mixed {
                    // -(1/dt) div u*, in the density-divided form of (9),
                    // and the compressibility as a rate: alpha (P - P^n)/dt^2
                    // (P^n is still in `p` here).
                    bi -= div_u[i] / dt;
                    bi += comp * p.p[i];
                }
                if diag > 0.0 {
                    b_out[o] = bi;
                    a.end_row(i, diag, dirichlet + comp)?;
                } else {
                    // Isolated with no compressibility: behave as Dirichlet.
                    b_out[o] = 0.0;
                    a.end_row(i, 1.0, 1.0)?;
                }
            }
            Ok(())
        })?;
        Ok(self.a.entries() as u32)
    }

    /// `2d / (lambda n0)` of the Laplacian (6) (1/m^2).
    pub(super) fn lap_coef(&self) -> f32 {
        let l0 = self.cfg.kernel.l0;
        2.0 * operators::DIM / (self.lap.lambda * l0 * l0 * self.lap.n0)
    }

    /// Solves the pressure equation with the configured operator (the
    /// Laplacian assembled or matrix-free, or the projection around it).
    pub(super) fn solve_pressure(
        &mut self,
        dt: f32,
    ) -> Result<(ppe::SolveReport, bool, u32), Error> {
        let cfg = self.cfg;
        let l0 = cfg.kernel.l0;
        let len = self.parts.len;
        let comp = cfg.pressure.compressibility / (dt * dt);
        let densities = self.densities();
        let mut free = [false; MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            free[k] = b.is_free();
        }
        let blend = match cfg.pressure.operator {
            crate::config::PpeOperator::Laplacian => None,
            crate::config::PpeOperator::Projection { blend } => Some(blend),
        };
        let (re_small, c0) = (cfg.kernel.re_small * l0, operators::DIM / self.small.n0);
        let (view, pressure) =
            ppe::ParticleView::split_pressure(&self.grid, &mut self.parts, densities);
        // The projection operator's particle data (before the diagonal is
        // set, and again for the solve).
        let projection_parts = || ppe::ProjectionParts {
            particles: view,
            free,
            re: re_small,
            c0,
            rows: len,
            cache: None,
        };
        // The projection's coefficients are evaluated once per solve into
        // the matrix slots the Laplacian leaves free, when they fit (else
        // at every product; the same bits either way).
        let mut cached = None;
        if let Some(blend) = blend {
            let (lap, col, val) = self.a.split_spare();
            cached = projection_parts().fill_cache(col, val);
            // The blended diagonal replaces the Laplacian's (the products
            // of the Laplacian read their own row data, not this diagonal).
            let mut parts = projection_parts();
            if let Some(fill) = cached {
                parts = parts.with_cache(col, val, fill);
            }
            let lap_diag = ppe::Operator::diag(&lap);
            parts.blended_diag(blend, comp, lap_diag, &mut self.work.r[..len]);
            self.a.set_diag(&self.work.r[..len]);
        }
        let (lap, col, val) = self.a.split_spare();
        let (slots, row_slots) = cached.map_or((0, 0), |f| (f.slots, f.row_slots));
        let (cache_col, coarse_col) = col.split_at_mut(slots);
        let (cache_val, coarse_val) = val.split_at_mut(slots);
        let (cache_val, scratch) = cache_val.split_at_mut(row_slots);
        let mut parts = projection_parts();
        if let Some(fill) = cached {
            parts = parts.with_cache(cache_col, cache_val, fill);
        }
        let (b, x, work) = (&self.b[..], &mut pressure[..], &mut self.work);
        let grid = &self.grid;
        let flags = view.flags;
        #[allow(clippy::too_many_arguments)]
        fn run<const N: usize, A: ppe::Operator>(
            c: &Config,
            op: &A,
            grid: &Grid<N>,
            flags: &[u8],
            spare: (&mut [u16], &mut [f32]),
            b: &[f32],
            x: &mut [f32],
            w: &mut ppe::Work<N>,
        ) -> Result<(ppe::SolveReport, u32), Error> {
            let (kind, tol, max) = (
                c.linear_solver.kind,
                c.linear_solver.tolerance,
                c.linear_solver.max_iterations,
            );
            use ppe::Operator;
            let op = &ppe::Counted::new(op);
            let mut coarse = None;
            if kind == crate::config::LinearSolverKind::PcgCoarse {
                // The probing products use `d` and `q`, which the solve
                // overwrites anyway.
                let n = op.rows();
                let (d, q) = (&mut w.d[..n], &mut w.q[..n]);
                let level = coarse::Coarse::build(op, grid, flags, spare.0, spare.1, d, q)?;
                coarse = Some(level);
            }
            let diag = op.diag();
            let r = match ppe::System::new(op, b, x, tol, max) {
                Ok(s) => match &mut coarse {
                    Some(coarse) => ppe::pcg_with(&s, x, w, |r, z| coarse.apply(diag, r, z)),
                    None => ppe::iterate(kind, &s, x, w),
                },
                Err(zero) => zero,
            };
            Ok((r, op.count()))
        }
        let spare = (coarse_col, coarse_val);
        let report = if M == 0 {
            // Matrix-free mode: the operator is recomputed from positions.
            let op = ppe::MatrixFree {
                particles: view,
                re: cfg.kernel.re_lap * l0,
                coef: 2.0 * operators::DIM / (self.lap.lambda * l0 * l0 * self.lap.n0),
                comp,
                diag: ppe::Operator::diag(&lap),
                rows: len,
            };
            match blend {
                None => run(&cfg, &op, grid, flags, spare, b, x, work),
                Some(blend) => {
                    let op = ppe::Projection::new(parts, &op, blend, comp, scratch);
                    run(&cfg, &op, grid, flags, spare, b, x, work)
                }
            }
        } else {
            match blend {
                None => run(&cfg, &lap, grid, flags, spare, b, x, work),
                Some(blend) => {
                    let op = ppe::Projection::new(parts, &lap, blend, comp, scratch);
                    run(&cfg, &op, grid, flags, spare, b, x, work)
                }
            }
        }?;
        Ok((report.0, cached.is_some(), report.1))
    }

    /// Correction (10)-(12) for fluid and free-body particles; the pressure
    /// force on every body, and the energy terms of the correction.
    pub(super) fn correct(&mut self, dt: f32) {
        let cfg = self.cfg;
        let l0 = cfg.kernel.l0;
        let re = cfg.kernel.re_small * l0;
        let n0 = self.small.n0;
        let form = cfg.pressure.gradient;
        let len = self.parts.len;
        let (p, grid, bodies) = (&self.parts, &self.grid, &self.bodies);
        let in_terms = |j: usize| p.flags[j] & ACTIVE != 0 && p.kind[j].in_pressure_terms();
        let d = self.densities();
        let (grad, pmin) = self.work.field_and_scalar();
        if form == GradientForm::Stabilised {
            // P^ of every particle, into scratch.
            crate::par::halves(&mut pmin[..len], |rows, out| {
                for (o, i) in rows.enumerate() {
                    out[o] = if p.active(i) {
                        operators::neighbour_min(grid, &p.x, &p.y, &p.p, i, re, in_terms)
                    } else {
                        p.p[i]
                    };
                }
            });
        }
        // The pressure gradient of each active rigid or free particle, into
        // the work's field (0 elsewhere): independent per particle, so the
        // halves may run on two threads (see `par`).
        let pmin = &*pmin;
        let grads = (&mut grad.x[..len], &mut grad.y[..len]);
        crate::par::halves(grads, |rows, (gx_out, gy_out)| {
            for (o, i) in rows.enumerate() {
                let moved = p.kind[i] == Kind::Rigid || moves_freely(p, bodies, i);
                let (gx, gy) = if p.active(i) && moved {
                    operators::gradient(grid, &p.x, &p.y, &p.p, pmin, i, re, n0, form, in_terms)
                } else {
                    (0.0, 0.0)
                };
                gx_out[o] = gx;
                gy_out[o] = gy;
            }
        });
        // Each gauge's face traction, at the positions and pressures of the
        // gradient above.
        for g in self.gauges.iter_mut() {
            let b = &bodies[g.body];
            (g.traction_value, g.point_traction) =
                g.face_traction(grid, p, pmin, (b.angle, b.start), (re, n0, l0), form);
        }
        // Pressure force on each body: -V sum grad P over its particles, in
        // particle order; the velocity change -dt grad P / rho of the free,
        // in place of the gradient.
        let mut force = [(0.0f64, 0.0f64); MAX_BODIES];
        let vol = l0 * l0;
        let dvel = grad;
        for i in 0..len {
            // The gradient, replaced by the velocity change.
            let (gx, gy) = (dvel.x[i], dvel.y[i]);
            dvel.x[i] = 0.0;
            dvel.y[i] = 0.0;
            let p = &self.parts;
            let rigid = p.kind[i] == Kind::Rigid;
            let free = moves_freely(p, &self.bodies, i);
            if !p.active(i) || !(free || rigid) {
                continue;
            }
            if rigid {
                let f = &mut force[p.body[i] as usize];
                f.0 -= (vol * gx) as f64;
                f.1 -= (vol * gy) as f64;
            }
            if free {
                let k = -dt / d.of(p.kind[i], p.body[i]);
                dvel.x[i] = k * gx;
                dvel.y[i] = k * gy;
            }
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            b.fx = force[k].0 as f32;
            b.fy = force[k].1 as f32;
            if let crate::rigid::Motion::Forced { vx, vy } = b.spec.motion {
                // The body pushes the fluid with -F while moving at (vx, vy).
                self.work_done.forced -=
                    dt as f64 * (vx as f64 * force[k].0 + vy as f64 * force[k].1);
            }
        }
        let m = self.particle_mass(cfg.physics.rho);
        let dvel = self.work.field();
        let p = &mut self.parts;
        let mut de = 0.0f64;
        for i in 0..len {
            let (du, dv) = (dvel.x[i], dvel.y[i]);
            if p.kind[i] == Kind::Fluid && p.active(i) {
                de -= ke2(p.u[i], p.v[i]);
            }
            p.u[i] += du;
            p.v[i] += dv;
            p.x[i] += dt * du;
            p.y[i] += dt * dv;
            if p.kind[i] == Kind::Fluid && p.active(i) {
                de += ke2(p.u[i], p.v[i]);
            }
        }
        self.work_done.pressure += 0.5 * m * de;
    }
}

/// Empty 45 deg sectors in a row that make a particle with `n* < beta n0`
/// a free-surface particle under [`SurfaceTest::Enclosure`]: two (a free
/// quarter-plane). A flat surface leaves three, a corner more; one alone
/// opens in the bulk of a deformed lattice (measured in the plate tank
/// while its square lattice settles), which is not a free surface.
pub(super) const ENCLOSURE_GAP: u32 = 2;

/// Distance (in `l0`) at which a particle touches a body for
/// [`SurfaceTest::Enclosure`]: the first ring of the lattice (`l0` and
/// `sqrt 2 l0`). Until then the body's particles fill no sector, so that a
/// body encloses a fluid particle once it touches it, not across an air
/// gap. Measured (plate, 10 deg, 0-0.06 s, transducer Cp at -L): bodies
/// filling their sectors across the gap 108.6, eq. (19) alone 75.3
/// (reference 47.9): an enclosure across the gap loads the plate before
/// the water touches it.
pub(super) const ENCLOSURE_TOUCH: f32 = 1.5;

/// The neighbour-distribution test of [`SurfaceTest::Distribution`]: whether
/// `|sum_j (r_j - r_i)|` over the included neighbours within `re` exceeds
/// `limit` in x or in y.
pub(super) fn one_sided<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    re: f32,
    limit: f32,
    include: impl Fn(usize) -> bool,
) -> bool {
    let (mut sx, mut sy) = (0.0f32, 0.0f32);
    let mut any = false;
    grid.for_each_neighbour(x, y, i, re, |j, dx, dy, _| {
        if include(j) {
            sx += dx;
            sy += dy;
            any = true;
        }
    });
    !any || sx.abs() > limit || sy.abs() > limit
}
