//! What the analyses read of a plate run ([`PlateRun`], recorded by
//! [`crate::run::plate`]): the transducer's Cp, re-filtered at another time
//! constant, the raw one-particle Cp, the contact time, the pressure
//! impulses, the energy created and the work done by the forced plate.

use crate::run::plate::PlateRun;

impl PlateRun {
    /// The overall Cp: the largest transducer reading over `0.5 rho U^2`.
    pub fn cp(&self) -> f64 {
        self.readings.iter().map(|g| g.0 as f64).fold(0.0, f64::max) / self.q
    }
    /// The largest transducer reading over `0.5 rho U^2` had the low-pass
    /// time constant been `tau` (s) instead of the case's: the same face
    /// averages through the gauge's own filter ([`mps_core::gauge::low_pass`],
    /// in f32), so that the case's `tau` gives [`PlateRun::cp`] bit for bit.
    pub fn cp_with_tau(&self, tau: f64) -> f64 {
        let ng = self.gauges.len();
        let mut y = vec![0.0f32; ng];
        let mut best = 0.0f32;
        for h in self.history.iter().skip(1) {
            for (k, f) in h.faces.iter().enumerate().take(ng) {
                y[k] = mps_core::gauge::low_pass(y[k], *f as f32, h.dt as f32, tau as f32);
                best = best.max(y[k]);
            }
        }
        best as f64 / self.q
    }
    /// The largest raw one-particle gauge peak over `0.5 rho U^2`.
    pub fn raw_cp(&self) -> f64 {
        self.gauges.iter().map(|g| g.1 as f64).fold(0.0, f64::max) / self.q
    }
    /// The largest raw one-particle load over the gauges over `0.5 rho U^2`:
    /// the point's particle columns' traction, unfiltered (see
    /// `mps_core::gauge`).
    pub fn raw_load_cp(&self) -> f64 {
        self.point_loads
            .iter()
            .map(|&g| g as f64)
            .fold(0.0, f64::max)
            / self.q
    }
    /// Start of the impact (s): the start of the first step whose plate
    /// force exceeds 5 % of its largest value.
    pub fn contact_time(&self) -> f64 {
        let fmax = self.history.iter().map(|h| h.force).fold(0.0, f64::max);
        self.history
            .iter()
            .find(|h| fmax > 0.0 && h.force > 0.05 * fmax)
            .map(|h| h.time - h.dt)
            .unwrap_or(f64::NAN)
    }
    /// Pressure impulse over `window` (s) from the contact: `integral p dt`
    /// at each gauge (Pa s) and `integral F dt` on the plate (N s/m).
    pub fn impulse(&self, window: f64) -> (Vec<f64>, f64) {
        let t0 = self.contact_time();
        let ng = self.gauges.len();
        let (mut g, mut f) = (vec![0.0f64; ng], 0.0f64);
        for h in &self.history {
            if h.time - h.dt >= t0 - 1e-12 && h.time <= t0 + window + 1e-12 {
                for (k, v) in h.gauges.iter().enumerate() {
                    g[k] += v * h.dt;
                }
                f += h.force * h.dt;
            }
        }
        (g, f)
    }
    /// `integral p dt` of each gauge's transducer input (the face traction or
    /// the face's particle pressures, before the low-pass) over `[t0, t1]`
    /// (s), steps cut at the ends (Pa s).
    pub fn face_impulse(&self, t0: f64, t1: f64) -> Vec<f64> {
        let ng = self.gauges.len();
        let mut g = vec![0.0f64; ng];
        for h in self.history.iter().skip(1) {
            let (a, b) = (h.time - h.dt, h.time);
            let overlap = b.min(t1) - a.max(t0);
            if overlap > 0.0 {
                for (k, v) in h.faces.iter().enumerate().take(ng) {
                    g[k] += v * overlap;
                }
            }
        }
        g
    }
    /// Largest transducer reading of each gauge over `0.5 rho U^2`
    /// ([`crate::analysis::cp::plate_cps`]'s per-gauge list).
    pub fn gauge_cps(&self) -> Vec<f64> {
        crate::analysis::cp::plate_cps(self).0
    }
    /// Largest energy created over the run (J/m), see
    /// [`mps_core::Energy::excess_over`], and its time (s).
    pub fn energy_excess(&self) -> (f64, f64) {
        let Some(e0) = self.history.first().map(|h| h.energy) else {
            return (f64::NAN, f64::NAN);
        };
        self.history
            .iter()
            .map(|h| (h.energy.excess_over(&e0), h.time))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |a, b| if b.0 > a.0 { b } else { a },
            )
    }
    /// Work done on the water by the forced plate over the run (J/m).
    pub fn forced_work(&self) -> f64 {
        match (self.history.first(), self.history.last()) {
            (Some(s), Some(e)) => e.energy.work.forced - s.energy.work.forced,
            _ => 0.0,
        }
    }
    /// Time of the overall peak (s).
    pub fn t_peak(&self) -> f64 {
        self.peak
            .as_ref()
            .map(|p| p.time as f64)
            .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use crate::run::validation::run_plate;
    use mps_core::cases::PlateCase;
    /// The re-filtered transducer reading at the case's own time constant
    /// is the reading the core reported, and no bandwidth reads more than
    /// the unfiltered transducer input: a plate of the paper's size touching a
    /// shallow pool, 3 ms.
    #[test]
    fn refiltered_transducer_matches_the_core() {
        let mut c = PlateCase::paper(4.0);
        c.fluid_nx = 80;
        c.fluid_ny = 12;
        c.tank.inner_width = 80;
        c.tank.side_height = 20;
        c.gap = 0.0005;
        let r = std::thread::Builder::new()
            .stack_size(crate::run::job::SOLVER_STACK)
            .spawn(move || {
                let slot = crate::output::progress::Slot::new("refilter", 0.003);
                run_plate(c, 0.003, "refilter", &slot).unwrap()
            })
            .unwrap()
            .join()
            .unwrap();
        let (cp, again) = (r.cp(), r.cp_with_tau(c.sensor_tau as f64));
        assert!(cp > 1.0, "the plate never loaded its gauges: Cp {cp}");
        assert_eq!(again, cp, "the refiltered peak against the core's gauge");
        let raw = r.cp_with_tau(0.0);
        for tau in [5.0e-5, 2.0e-4, 5.0e-4] {
            assert!(r.cp_with_tau(tau) <= raw * (1.0 + 1e-6), "tau {tau}");
        }
    }
}
