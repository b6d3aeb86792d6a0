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

/// One step of the transducer's first-order low-pass of time constant
/// `tau` (s), discretised exactly for a step of `dt`: the reading `y` moves
/// towards the face average `x` by `1 - exp(-dt/tau)` of the gap; `tau = 0`
/// passes `x` through. The one filter of the project: a caller that applies
/// another bandwidth to a run's recorded face averages calls it too, and with
/// the gauge's `tau` gets the gauge's readings bit for bit.
///
/// ```
/// use mps_core::gauge::low_pass;
/// assert_eq!(low_pass(1.0, 5.0, 1e-4, 0.0), 5.0);
/// let y = low_pass(0.0, 1.0, 1e-4, 1e-4); // one time constant: 1 - 1/e
/// assert!((y - 0.632_120_6).abs() < 1e-6);
/// ```
pub fn low_pass(y: f32, x: f32, dt: f32, tau: f32) -> f32 {
    if tau > 0.0 {
        let a = 1.0 - crate::math::expf(-dt / tau);
        y + a * (x - y)
    } else {
        x
    }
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
        self.reading = low_pass(self.reading, f, dt, self.tau);
        if self.reading > self.reading_max {
            self.reading_max = self.reading;
            self.reading_t_max = time;
        }
    }
}
