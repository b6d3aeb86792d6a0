//! Building a case: particles, rectangles, bodies, gauges and their transducers.

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// Adds one particle at rest. Returns its index.
    pub fn add_particle(&mut self, kind: Kind, x: f32, y: f32) -> Result<usize, Error> {
        self.check_configured()?;
        let i = self.parts.len;
        fits(i < N, "particles", N)?;
        require(
            kind != Kind::Rigid,
            Param::Kind,
            "rigid particles are added with add_body",
        )?;
        if self.grid.coords(x, y).is_none() {
            return Err(Error::OutOfDomain { particle: i });
        }
        self.push_raw(kind, 0, x, y);
        Ok(i)
    }

    pub(super) fn push_raw(&mut self, kind: Kind, body: u8, x: f32, y: f32) {
        let p = &mut self.parts;
        let i = p.len;
        p.x[i] = x;
        p.y[i] = y;
        p.u[i] = 0.0;
        p.v[i] = 0.0;
        p.p[i] = 0.0;
        p.n[i] = 0.0;
        p.kind[i] = kind;
        p.body[i] = body;
        p.flags[i] = ACTIVE;
        p.len += 1;
    }

    /// Adds an `nx x ny` block of particles of `kind` at spacing `l0`, the
    /// first at `(x0, y0)`, row by row. Returns the index range's start.
    pub fn add_rect(
        &mut self,
        kind: Kind,
        x0: f32,
        y0: f32,
        nx: u32,
        ny: u32,
    ) -> Result<usize, Error> {
        self.check_configured()?;
        let start = self.parts.len;
        // In u64: `nx ny` overflows a 32-bit usize.
        let total = nx as u64 * ny as u64;
        if total == 0 {
            return Ok(start);
        }
        fits(start as u64 + total <= N as u64, "particles", N)?;
        let l0 = self.cfg.kernel.l0;
        for j in 0..ny {
            for i in 0..nx {
                self.add_particle(kind, x0 + i as f32 * l0, y0 + j as f32 * l0)?;
            }
        }
        Ok(start)
    }

    /// Adds a rigid body (a rectangle or a wedge, see [`Shape`]); returns
    /// its index.
    pub fn add_body(&mut self, spec: BodySpec) -> Result<usize, Error> {
        self.check_configured()?;
        fits(self.bodies.len() < MAX_BODIES, "bodies", MAX_BODIES)?;
        let sized = spec.nx != 0 && spec.ny != 0;
        require(sized, Param::BodySize, "nx and ny must be >= 1")?;
        let placed = spec.cx.is_finite() && spec.cy.is_finite() && spec.angle.is_finite();
        require(placed, Param::BodyPosition, "must be finite")?;
        if let Shape::Wedge { deadrise } = spec.shape {
            let ok =
                deadrise.is_finite() && deadrise > 0.0 && deadrise < core::f32::consts::FRAC_PI_2;
            require(ok, Param::Deadrise, "must be in (0, pi/2) rad")?;
        }
        match spec.motion {
            Motion::Free { density } => {
                let ok = density.is_finite() && density > 0.0;
                require(ok, Param::BodyDensity, "must be > 0")?;
            }
            Motion::Forced { vx, vy } => {
                let ok = vx.is_finite() && vy.is_finite();
                require(ok, Param::BodyVelocity, "must be finite")?;
            }
        }
        let start = self.parts.len;
        // In u64: a wedge's `2 nx ny` overflows a 32-bit usize.
        let room = start as u64 + spec.particle_count() <= N as u64;
        fits(room, "particles", N)?;
        let count = spec.particle_count() as usize;
        let (vx, vy) = match spec.motion {
            Motion::Free { .. } => (0.0, 0.0),
            Motion::Forced { vx, vy } => (vx, vy),
        };
        let body = Body {
            spec,
            start,
            count,
            cx: spec.cx,
            cy: spec.cy,
            angle: spec.angle,
            vx,
            vy,
            omega: 0.0,
            fx: 0.0,
            fy: 0.0,
        };
        let index = self.bodies.len();
        for _ in 0..count {
            self.push_raw(Kind::Rigid, index as u8, 0.0, 0.0);
        }
        let p = &mut self.parts;
        body.place(self.cfg.kernel.l0, &mut p.kinematics());
        for i in start..start + count {
            if self.grid.coords(p.x[i], p.y[i]).is_none() {
                p.len = start;
                return Err(Error::OutOfDomain { particle: i });
            }
        }
        // Cannot fail: checked above.
        let _ = self.bodies.push(body);
        Ok(index)
    }

    /// Adds a point gauge on `body` at the body-frame point `(local_x,
    /// local_y)` (m): its transducer reading is the point reading.
    pub fn add_gauge(&mut self, body: usize, local_x: f32, local_y: f32) -> Result<usize, Error> {
        self.add_transducer(body, local_x, local_y, 0.0, 0.0)
    }

    /// Adds a gauge whose transducer reading averages the pressure over a
    /// face of length `face` (m) along the body's x axis, centred on the
    /// point, and low-passes it with time constant `tau` (s); see
    /// [`crate::gauge`].
    ///
    /// The face is the rectangle's: particles whose body-frame `y` is within
    /// `l0/2` of the point's, along the body's x axis. On a wedge the same
    /// rule applies (it does not follow the inclined faces), so there a
    /// point gauge (`face = 0`) is the meaningful reading. It reads the
    /// particles' pressures until [`Solver::set_sensor`] says otherwise; its
    /// face traction is computed either way, over up to
    /// [`crate::gauge::TRACTION_BEHIND`] layers behind the row (as far as
    /// `re_small` reaches water beyond the row: a radius of 3.5 `l0` or more
    /// is a capacity error here).
    pub fn add_transducer(
        &mut self,
        body: usize,
        local_x: f32,
        local_y: f32,
        face: f32,
        tau: f32,
    ) -> Result<usize, Error> {
        self.check_configured()?;
        let b = *self.bodies.get(body).ok_or(Error::UnknownBody { body })?;
        fits(self.gauges.len() < MAX_GAUGES, "gauges", MAX_GAUGES)?;
        let placed = local_x.is_finite() && local_y.is_finite();
        require(placed, Param::GaugePosition, "must be finite")?;
        non_negative(face, Param::GaugeFace)?;
        non_negative(tau, Param::GaugeTimeConstant)?;
        let l0 = self.cfg.kernel.l0;
        let r2max = (GAUGE_RADIUS * l0) * (GAUGE_RADIUS * l0);
        let mut particles = [0u32; GAUGE_PARTICLES];
        let mut count = 0u8;
        for k in 0..b.count {
            let (qx, qy) = b.local(k, l0);
            let dx = qx - local_x;
            let dy = qy - local_y;
            if dx * dx + dy * dy <= r2max && (count as usize) < GAUGE_PARTICLES {
                particles[count as usize] = (b.start + k) as u32;
                count += 1;
            }
        }
        require(
            count != 0,
            Param::GaugePosition,
            "no body particle within 0.75 l0 of it",
        )?;
        // The face: particles of the point's row (within l0/2 of local_y)
        // whose strip [qx - l0/2, qx + l0/2] overlaps [x - face/2, x + face/2].
        let (mut face_particles, mut face_weights) =
            ([0u32; GAUGE_PARTICLES], [0.0f32; GAUGE_PARTICLES]);
        let mut face_count = 0u8;
        if face > 0.0 {
            let (lo, hi) = (local_x - 0.5 * face, local_x + 0.5 * face);
            let mut total = 0.0f32;
            for k in 0..b.count {
                let (qx, qy) = b.local(k, l0);
                if !((qy - local_y).abs() <= 0.5 * l0) {
                    continue;
                }
                let overlap = crate::math::minf(qx + 0.5 * l0, hi) - maxf(qx - 0.5 * l0, lo);
                if overlap > 0.0 {
                    let room = (face_count as usize) < GAUGE_PARTICLES;
                    fits(room, "gauge face particles", GAUGE_PARTICLES)?;
                    face_particles[face_count as usize] = (b.start + k) as u32;
                    face_weights[face_count as usize] = overlap;
                    total += overlap;
                    face_count += 1;
                }
            }
            require(
                face_count != 0,
                Param::GaugeFace,
                "covers no body particle of the gauge's row",
            )?;
            for w in face_weights[..face_count as usize].iter_mut() {
                *w /= total;
            }
        } else {
            let w = 1.0 / count as f32;
            for k in 0..count as usize {
                face_particles[k] = particles[k];
                face_weights[k] = w;
            }
            face_count = count;
        }
        let behind = self.traction_face(&b, local_y, &face_particles[..face_count as usize])?;
        let g = Gauge {
            body,
            local_x,
            local_y,
            particles,
            count,
            face,
            tau,
            face_particles,
            face_weights,
            face_count,
            value: 0.0,
            max: 0.0,
            t_max: 0.0,
            step_max: 0,
            reading: 0.0,
            reading_max: 0.0,
            reading_t_max: 0.0,
            face_value: 0.0,
            behind,
            traction_value: 0.0,
            point_traction: 0.0,
            point_traction_max: 0.0,
            sensor: Sensor::Pressure,
        };
        let index = self.gauges.len();
        let _ = self.gauges.push(g);
        Ok(index)
    }

    /// Sets what gauge `gauge`'s transducer reads (see [`crate::gauge`]);
    /// its readings start again from 0.
    pub fn set_sensor(&mut self, gauge: usize, sensor: Sensor) -> Result<(), Error> {
        let g = self
            .gauges
            .get_mut(gauge)
            .ok_or(Error::UnknownGauge { gauge })?;
        g.sensor = sensor;
        g.reading = 0.0;
        g.reading_max = 0.0;
        g.reading_t_max = 0.0;
        Ok(())
    }

    /// The traction reading's layers behind the face's `row` (see
    /// [`crate::gauge`]): for each row particle, the body particles of its
    /// column (body-frame `x` within `l0/2`) one and two layers inwards, as
    /// far as the small radius reaches water beyond the row (`re_small -
    /// l0`), inwards as [`Gauge::inward`] says.
    fn traction_face(
        &self,
        b: &crate::rigid::Body,
        local_y: f32,
        row: &[u32],
    ) -> Result<[u16; TRACTION_BEHIND * GAUGE_PARTICLES], Error> {
        let l0 = self.cfg.kernel.l0;
        let reach = (self.cfg.kernel.re_small - 1.0) * l0;
        let inward = crate::gauge::inward_of(local_y);
        let mut behind = [NO_PARTICLE; TRACTION_BEHIND * GAUGE_PARTICLES];
        for (c, &i) in row.iter().enumerate() {
            let (cx, cy) = b.local(i as usize - b.start, l0);
            for k in 0..b.count {
                let (qx, qy) = b.local(k, l0);
                let depth = inward * (qy - cy);
                if (qx - cx).abs() > 0.5 * l0 || depth < 0.5 * l0 || depth >= reach + 0.5 * l0 {
                    continue;
                }
                // Layer `l + 1` inwards of the row.
                let l = (depth / l0 + 0.5) as usize - 1;
                fits(
                    l < TRACTION_BEHIND,
                    "gauge traction layers",
                    TRACTION_BEHIND,
                )?;
                fits(
                    k < NO_PARTICLE as usize,
                    "gauge traction body particles",
                    NO_PARTICLE as usize,
                )?;
                behind[l * GAUGE_PARTICLES + c] = k as u16;
            }
        }
        Ok(behind)
    }
}
