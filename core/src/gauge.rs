//! Pressure gauges fixed on a body.
//!
//! A gauge is a point given in the body's frame (metres from its centre).
//! Its value each step is the mean pressure of the body particles within
//! [`GAUGE_RADIUS`] `l0` of the point (on a lattice, the one or two particles
//! nearest to it: a point half-way between two particles reads both). The
//! running maximum and its time are kept, so that the paper's
//! `Cp = P_max / (0.5 rho U^2)` (second eq. (20)) follows.

/// Radius, in `l0`, of the particles a gauge averages.
pub const GAUGE_RADIUS: f32 = 0.75;
/// Most particles one gauge averages.
pub const GAUGE_PARTICLES: usize = 4;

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
    /// Particles averaged.
    pub particles: [u32; GAUGE_PARTICLES],
    /// How many of `particles` are used.
    pub count: u8,
    /// Value after the last step (Pa).
    pub value: f32,
    /// Largest value so far (Pa).
    pub max: f32,
    /// Time of the largest value (s).
    pub t_max: f32,
    /// Step of the largest value.
    pub step_max: u32,
}
