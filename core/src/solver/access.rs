//! Reading the state, the two setters a caller may use between steps, and rebinning after them.

use super::*;

impl<const N: usize, const M: usize> Solver<N, M> {
    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// Particles in use.
    pub fn len(&self) -> usize {
        self.parts.len
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.parts.len == 0
    }

    /// Read access to the particle arrays.
    pub fn particles(&self) -> &Particles<N> {
        &self.parts
    }

    /// Kind of particle `i` (`None` past the end).
    pub fn kind(&self, i: usize) -> Option<Kind> {
        (i < self.parts.len).then(|| self.parts.kind[i])
    }

    /// Whether particle `i` is a free-surface particle after the last step.
    pub fn is_surface(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & SURFACE != 0
    }

    /// Whether particle `i` was flagged as free surface in the last step
    /// although its neighbours surround it ([`StepReport::surface_enclosed`]).
    pub fn is_enclosed_surface(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & ENCLOSED != 0
    }

    /// Whether particle `i`'s pressure was negative in the last step's
    /// solve and clamped to 0 ([`StepReport::clamped`]).
    pub fn is_clamped(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.flags[i] & CLAMPED != 0
    }

    /// Whether particle `i` is still in the computation.
    pub fn is_active(&self, i: usize) -> bool {
        i < self.parts.len && self.parts.active(i)
    }

    /// Count of particles of `kind`.
    pub fn count(&self, kind: Kind) -> usize {
        self.parts.kind[..self.parts.len]
            .iter()
            .filter(|k| **k == kind)
            .count()
    }

    /// The active fluid particle nearest the point `(x, y)` (m) and its
    /// distance (m); the lowest index among equally near ones; `None`
    /// without active fluid. A linear scan: for probes, not the step.
    ///
    /// ```
    /// use mps_core::{Config, Kind, Solver};
    /// let mut s: Box<Solver<256, { 256 * 56 }>> = Box::new(Solver::new());
    /// let mut cfg = Config::default();
    /// cfg.kernel.l0 = 0.01;
    /// cfg.domain = mps_core::Domain { xmin: -0.05, ymin: -0.05, xmax: 0.15, ymax: 0.15 };
    /// s.reset(cfg).unwrap();
    /// s.add_rect(Kind::Fluid, 0.0, 0.0, 4, 4).unwrap();
    /// let (i, d) = s.nearest_fluid(0.031, 0.012).unwrap();
    /// assert_eq!((s.particles().x[i], s.particles().y[i]), (0.03, 0.01));
    /// assert!((d - 0.002_236).abs() < 1e-6);
    /// ```
    pub fn nearest_fluid(&self, x: f32, y: f32) -> Option<(usize, f32)> {
        let p = &self.parts;
        let mut near: Option<(usize, f32)> = None;
        for i in 0..p.len {
            if p.kind[i] != Kind::Fluid || !p.active(i) {
                continue;
            }
            let (dx, dy) = (p.x[i] - x, p.y[i] - y);
            let d2 = dx * dx + dy * dy;
            if near.is_none_or(|(_, b)| d2 < b) {
                near = Some((i, d2));
            }
        }
        near.map(|(i, d2)| (i, libm::sqrtf(d2)))
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The gauges.
    pub fn gauges(&self) -> &[Gauge] {
        &self.gauges
    }

    /// Simulated time (s).
    pub fn time(&self) -> f32 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The step (s) that the next [`Solver::step`] takes from the state
    /// now: eq. (20) with the bodies' limits, before any caller's bound.
    /// Lets a caller share the time left to an end between the last steps
    /// instead of ending on a sliver. Errors as a step would (an
    /// unconfigured solver, a bad step).
    pub fn next_dt(&self) -> Result<f32, Error> {
        self.check_configured()?;
        self.time_step(f32::INFINITY).map(|(dt, _)| dt)
    }

    /// Report of the last step.
    pub fn last_report(&self) -> StepReport {
        self.last
    }

    /// Lattice constants of the small radius (number density, gradient).
    pub fn lattice_small(&self) -> Lattice {
        self.small
    }

    /// Lattice constants of the Laplacian radius.
    pub fn lattice_lap(&self) -> Lattice {
        self.lap
    }

    /// The neighbour grid.
    #[cfg(feature = "internals")]
    pub fn grid(&self) -> &Grid<N> {
        &self.grid
    }

    /// The PPE matrix of the last step.
    #[cfg(feature = "internals")]
    pub fn matrix(&self) -> &Csr<N, M> {
        &self.a
    }

    /// Sets particle `i`'s velocity (for initial conditions and tests).
    pub fn set_velocity(&mut self, i: usize, u: f32, v: f32) -> Result<(), Error> {
        self.check_index(i)?;
        self.parts.u[i] = u;
        self.parts.v[i] = v;
        Ok(())
    }

    /// Sets particle `i`'s position (for tests; rigid particles are rebuilt
    /// from their body at the end of each step).
    pub fn set_position(&mut self, i: usize, x: f32, y: f32) -> Result<(), Error> {
        self.check_index(i)?;
        self.parts.x[i] = x;
        self.parts.y[i] = y;
        Ok(())
    }

    /// The error of the setters for an index `i` past the particles.
    fn check_index(&self, i: usize) -> Result<(), Error> {
        require(i < self.parts.len, Param::Particle, "index past the end")
    }

    /// Bins all active particles. Fluid particles outside the domain are
    /// deactivated and counted; a body particle outside is an error.
    pub fn rebin(&mut self) -> Result<(), Error> {
        self.check_configured()?;
        let len = self.parts.len;
        let flags = &mut self.parts.flags;
        let kinds = &self.parts.kind;
        let mut bad_body: Option<usize> = None;
        let mut dropped = 0u32;
        // First pass: find leavers (binning reads flags, so mark afterwards).
        {
            let (x, y) = (&self.parts.x, &self.parts.y);
            let g = &mut self.grid;
            let fl: &[u8] = &flags[..];
            // Collect the indices of out-of-domain particles into the work's `d`.
            let outs = &mut self.work.d;
            let mut nout = 0usize;
            g.bin(
                x,
                y,
                len,
                |i| fl[i] & ACTIVE != 0,
                |i| {
                    outs[nout] = i as f32;
                    nout += 1;
                },
            );
            for &o in &outs[..nout] {
                let i = o as usize;
                match kinds[i] {
                    Kind::Rigid | Kind::Wall | Kind::Dummy => {
                        if bad_body.is_none() {
                            bad_body = Some(i);
                        }
                    }
                    Kind::Fluid => {
                        flags[i] &= !(ACTIVE | SURFACE | UNKNOWN);
                        dropped += 1;
                    }
                }
            }
        }
        self.out_count += dropped;
        if let Some(i) = bad_body {
            return Err(Error::OutOfDomain { particle: i });
        }
        Ok(())
    }
}
