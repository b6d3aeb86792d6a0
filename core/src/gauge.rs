//! Pressure gauges fixed on a body: a point reading and a transducer.
//!
//! A gauge is a point given in the body's frame (metres from its centre).
//! Each step it gives two readings:
//! - the **point reading** [`Gauge::value`]: the mean pressure of the body
//!   particles within [`GAUGE_RADIUS`] `l0` of the point (on a lattice, the
//!   one or two particles nearest to it), with its running maximum: the
//!   paper's `P_max` of `Cp = P_max / (0.5 rho U^2)` (second eq. (20));
//! - the **transducer reading** [`Gauge::reading`]: what a pressure
//!   transducer of a finite face and a finite bandwidth would record. The
//!   pressure is averaged over a sensing face of length `face` along the
//!   body's x axis, centred on the point, over the body particles of the
//!   point's row, each weighted by the length of its own `l0`-wide strip
//!   that lies on the face; then passed through a first-order low-pass of
//!   time constant `tau` (bandwidth `1/(2 pi tau)`), discretised exactly
//!   for the step, `y += (1 - exp(-dt/tau)) (x - y)`. With `face = 0` and
//!   `tau = 0` the reading is the point reading.
//!
//! A particle's peak at one step converges with neither `l0` nor `dt` (it
//! is a sample of a field that is singular at an impact); a face and a
//! bandwidth fixed in metres and seconds make the reading a quantity that
//! can converge, as a tank test's transducer does.

/// Radius, in `l0`, of the particles a point reading averages.
pub const GAUGE_RADIUS: f32 = 0.75;
/// Most particles one gauge averages (point reading and face together).
pub const GAUGE_PARTICLES: usize = 24;

/// A gauge and its readings.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Gauge {
    /// Body it is fixed on.
    pub body: usize,
    /// Point in the body frame, x (m).
    pub local_x: f32,
    /// Point in the body frame, y (m).
    pub local_y: f32,
    /// Particles of the point reading.
    pub particles: [u32; GAUGE_PARTICLES],
    /// How many of `particles` are used.
    pub count: u8,
    /// Length of the sensing face (m), 0 for the point reading.
    pub face: f32,
    /// Time constant of the low-pass (s), 0 for none.
    pub tau: f32,
    /// Particles of the face and their weights (sum 1).
    pub face_particles: [u32; GAUGE_PARTICLES],
    /// Weight of each face particle.
    pub face_weights: [f32; GAUGE_PARTICLES],
    /// How many of `face_particles` are used.
    pub face_count: u8,
    /// Point reading after the last step (Pa).
    pub value: f32,
    /// Largest point reading so far (Pa): the raw particle peak.
    pub max: f32,
    /// Time of `max` (s).
    pub t_max: f32,
    /// Step of `max`.
    pub step_max: u32,
    /// Face average after the last step, before the low-pass (Pa): lets a
    /// caller apply another bandwidth to the same run.
    pub face_value: f32,
    /// Transducer reading after the last step (Pa).
    pub reading: f32,
    /// Largest transducer reading so far (Pa).
    pub reading_max: f32,
    /// Time of `reading_max` (s).
    pub reading_t_max: f32,
}

impl Gauge {
    /// Updates both readings from the particle pressures `p` after a step
    /// of `dt` ending at `time` (step `step`).
    pub(crate) fn update(&mut self, p: &[f32], dt: f32, time: f32, step: u32) {
        let mut s = 0.0f32;
        for k in 0..self.count as usize {
            s += p[self.particles[k] as usize];
        }
        self.value = s / self.count as f32;
        if self.value > self.max {
            self.max = self.value;
            self.t_max = time;
            self.step_max = step;
        }
        let mut f = 0.0f32;
        for k in 0..self.face_count as usize {
            f += self.face_weights[k] * p[self.face_particles[k] as usize];
        }
        self.face_value = f;
        self.reading = if self.tau > 0.0 {
            let a = 1.0 - crate::math::expf(-dt / self.tau);
            self.reading + a * (f - self.reading)
        } else {
            f
        };
        if self.reading > self.reading_max {
            self.reading_max = self.reading;
            self.reading_t_max = time;
        }
    }
}
