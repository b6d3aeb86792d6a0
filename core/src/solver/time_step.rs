//! Phase 1, the time step (20), with the bodies' limits: `body_courant` on the
//! approach and at the contact, `contact_courant` while a body wets
//! ([`crate::contact`]).

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Phase 1, the time step (20): `dt = min(dt_max, C l0 / u_max)` over
    /// the moving particles, `C_b l0 / |u_body|` while a body is near the
    /// water, the explicit viscosity's limit and the caller's `max_dt`.
    /// Returns `dt` and `u_max`.
    pub(super) fn time_step(&self, max_dt: f32) -> Result<(f32, f32), Error> {
        let cfg = self.cfg;
        let len = self.parts.len;
        let l0 = cfg.kernel.l0;
        let (mut umax, mut ubody) = (0.0f32, 0.0f32);
        for i in 0..len {
            let k = self.parts.kind[i];
            if self.parts.active(i) && (k == Kind::Fluid || k == Kind::Rigid) {
                let (u, v) = (self.parts.u[i], self.parts.v[i]);
                umax = maxf(umax, u * u + v * v);
                if k == Kind::Rigid {
                    ubody = maxf(ubody, u * u + v * v);
                }
            }
        }
        let umax = sqrtf(umax);
        let mut dt = cfg.time.dt_max;
        if umax > 0.0 {
            let c = cfg.time.courant * l0 / umax;
            if c < dt {
                dt = c;
            }
        }
        // The contact step: once a body is wet, its contact point (while
        // it wets) or nothing (once wetted) replaces `body_courant`.
        let mut contact = false;
        if cfg.time.contact_courant > 0.0 && ubody > 0.0 {
            let ub = sqrtf(ubody);
            for w in self.wetting.iter().take(self.bodies.len()) {
                if w.span.is_none() {
                    continue;
                }
                contact = true;
                if !w.wetting() {
                    continue;
                }
                let c = match w.speed() {
                    Some(uc) => cfg.time.contact_courant * l0 / maxf(uc, ub),
                    // Not measured yet (the first contact): the body's own.
                    None if cfg.time.body_courant > 0.0 => cfg.time.body_courant * l0 / ub,
                    None => dt,
                };
                if c < dt {
                    dt = c;
                }
            }
            // Growth by at most `step_change` a step: the divergence
            // source goes as 1/dt (see the approach below).
            let grow = self.last.dt * (1.0 + cfg.time.step_change);
            if contact && self.last.dt > 0.0 && grow < dt {
                dt = grow;
            }
        }
        if !contact && cfg.time.body_courant > 0.0 && ubody > 0.0 {
            let ub = sqrtf(ubody);
            let c = cfg.time.body_courant * l0 / ub;
            if c < dt {
                let margin = cfg.kernel.re_lap * l0 + dt * (umax + ub);
                if self.body_near_fluid(margin) {
                    dt = c;
                } else {
                    // On the approach the step shrinks towards `c` by at
                    // most `step_change` of itself a step, reaching it as the
                    // gap reaches the margin: a sudden four-fold cut of
                    // `dt` scales the non-hydrostatic part of the pressure
                    // (the divergence source goes as 1/dt) four-fold in one
                    // step, which pulled the whole plate tank negative for
                    // that step (8411 of 10 000 pressures clamped at 33.9 ms).
                    let ramp = c + cfg.time.step_change * (self.body_gap() - margin) / ub;
                    if ramp < dt {
                        dt = ramp;
                    }
                }
            }
        }
        if cfg.physics.nu > 0.0 {
            // Explicit viscosity: the diffusion number nu dt / l0^2.
            let dv = cfg.time.viscous_number * l0 * l0 / cfg.physics.nu;
            if dv < dt {
                dt = dv;
            }
        }
        if max_dt.is_finite() && max_dt > 0.0 && max_dt < dt {
            dt = max_dt;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::NonFinite {
                step: self.steps,
                particle: 0,
                field: Field::Dt,
            });
        }
        // A step the f32 clock cannot register would repeat for ever.
        if self.time + dt == self.time {
            return Err(Error::Stalled {
                step: self.steps,
                time: self.time,
                dt,
            });
        }

        Ok((dt, umax))
    }

    /// The bounding box `(x0, y0, x1, y1)` of body `b`'s particles, or
    /// `None` when none of them moves (a body at rest gates no step).
    pub(super) fn moving_box(&self, b: &Body) -> Option<(f32, f32, f32, f32)> {
        let p = &self.parts;
        let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
        let mut moving = false;
        for i in b.start..b.start + b.count {
            x0 = crate::math::minf(x0, p.x[i]);
            x1 = maxf(x1, p.x[i]);
            y0 = crate::math::minf(y0, p.y[i]);
            y1 = maxf(y1, p.y[i]);
            moving |= p.u[i] != 0.0 || p.v[i] != 0.0;
        }
        moving.then_some((x0, y0, x1, y1))
    }

    /// Whether a moving body's particles come within `margin` (m) of an
    /// active fluid particle: the bounding box of each moving body, grown by
    /// `margin`, holds one. Gates [`TimeStep::body_courant`](crate::config::TimeStep::body_courant) to the contact,
    /// where it is needed; a body in the air or at rest keeps the step of (20).
    pub(super) fn body_near_fluid(&self, margin: f32) -> bool {
        let p = &self.parts;
        for b in self.bodies.iter() {
            let Some((x0, y0, x1, y1)) = self.moving_box(b) else {
                continue;
            };
            let (x0, y0, x1, y1) = (x0 - margin, y0 - margin, x1 + margin, y1 + margin);
            for i in 0..p.len {
                if p.kind[i] == Kind::Fluid
                    && p.active(i)
                    && p.x[i] >= x0
                    && p.x[i] <= x1
                    && p.y[i] >= y0
                    && p.y[i] <= y1
                {
                    return true;
                }
            }
        }
        false
    }

    /// Updates each moving body's [`crate::contact::Wetting`] from the
    /// positions at the end of a step (the grid is binned on the predicted
    /// ones, within a spacing of them: the wet radius stays well inside a
    /// cell).
    pub(super) fn track_wetting(&mut self) {
        let l0 = self.cfg.kernel.l0;
        let radius = crate::contact::WET_RADIUS * l0;
        let p = &self.parts;
        let mut spans = [(None, (0.0f32, 0.0f32)); MAX_BODIES];
        for (k, b) in self.bodies.iter().enumerate() {
            if self.moving_box(b).is_none() {
                continue;
            }
            let (c, s) = (crate::math::cosf(b.angle), crate::math::sinf(b.angle));
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            let mut span: Option<(f32, f32)> = None;
            for i in b.start..b.start + b.count {
                let a = (p.x[i] - b.cx) * c + (p.y[i] - b.cy) * s;
                lo = crate::math::minf(lo, a);
                hi = maxf(hi, a);
                let mut wet = false;
                self.grid
                    .for_each_neighbour(&p.x, &p.y, i, radius, |j, _, _, _| {
                        wet |= p.kind[j] == Kind::Fluid && p.active(j);
                    });
                if wet {
                    span = Some(match span {
                        None => (a, a),
                        Some((s0, s1)) => (crate::math::minf(s0, a), maxf(s1, a)),
                    });
                }
            }
            spans[k] = (span, (lo, hi));
        }
        for (w, (span, extent)) in self.wetting.iter_mut().zip(spans.iter()) {
            w.update(*span, *extent, self.time, l0);
        }
    }

    /// Each body's wetting (tracked only when `contact_courant > 0`).
    pub fn wetting(&self) -> &[crate::contact::Wetting] {
        &self.wetting[..self.bodies.len()]
    }

    /// The smallest distance (m, in the max norm) from a moving body's
    /// bounding box to an active fluid particle; `f32::MAX` without one.
    pub(super) fn body_gap(&self) -> f32 {
        let p = &self.parts;
        let mut gap = f32::MAX;
        for b in self.bodies.iter() {
            let Some((x0, y0, x1, y1)) = self.moving_box(b) else {
                continue;
            };
            for i in 0..p.len {
                if p.kind[i] == Kind::Fluid && p.active(i) {
                    let d = maxf(
                        maxf(x0 - p.x[i], p.x[i] - x1),
                        maxf(y0 - p.y[i], p.y[i] - y1),
                    );
                    gap = crate::math::minf(gap, maxf(d, 0.0));
                }
            }
        }
        gap
    }
}
