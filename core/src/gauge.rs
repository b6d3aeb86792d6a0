//! Pressure gauges fixed on a body: a point reading and a transducer.
//!
//! A gauge is a point given in the body's frame (metres from its centre).
//! Each step it gives two readings:
//! - the **point reading** [`Gauge::value`]: the mean pressure of the body
//!   particles within [`GAUGE_RADIUS`] `l0` of the point (on a lattice, the
//!   one or two particles nearest to it), with its running maximum: the
//!   paper's `P_max` of `Cp = P_max / (0.5 rho U^2)` (second eq. (20));
//! - the **transducer reading** [`Gauge::reading`]: what a pressure
//!   transducer of a finite face and a finite bandwidth would record. Its
//!   input ([`Gauge::face_value`]) is one of two, the gauge's [`Sensor`]:
//!   - [`Sensor::Pressure`]: the body particles' pressures averaged over a
//!     sensing face of length `face` along the body's x axis, centred on
//!     the point, over the particles of the point's row, each weighted by
//!     the length of its own `l0`-wide strip that lies on the face;
//!   - [`Sensor::Traction`] ([`Gauge::traction_value`], computed whatever
//!     the sensor): the force the water exerts on the face, over the face's
//!     length. It is the normal part of the body's pressure force
//!     `-l0^2 <grad P>_k` (4), as in [`crate::rigid::Body::fx`], summed over
//!     each column of the face (the row and the layers behind it that reach
//!     water beyond the row), weighted like the pressure's strips, counting
//!     only the pairs with the water on the face's side (a body's internal
//!     pairs cancel in its total force, not in a part of it). A uniform
//!     pressure `P` on the square lattice reads `P` exactly. The particles'
//!     own pressures are PPE unknowns whose values beside the wall are not
//!     the wall's load: halving the step raises them while the force stays
//!     (docs/impact-physics.md), so this input, which sums to the body's
//!     force, is the one to compare with a reference.
//!
//!   Either is passed through a first-order low-pass of time constant
//!   `tau` (bandwidth `1/(2 pi tau)`), discretised exactly for the step,
//!   `y += (1 - exp(-dt/tau)) (x - y)`. With `face = 0`, `tau = 0` and the
//!   pressure sensor the reading is the point reading.
//!
//! A particle's peak at one step converges with neither `l0` nor `dt` (it
//! is a sample of a field that is singular at an impact); a face and a
//! bandwidth fixed in metres and seconds make the reading a quantity that
//! can converge, as a tank test's transducer does.

use crate::config::GradientForm;
use crate::grid::Grid;
use crate::math::{cosf, sinf};
use crate::operators;
use crate::particles::{Kind, Particles};

/// What a gauge's transducer reading takes as its input.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Sensor {
    /// The face average of the body particles' own pressures (the row's).
    #[default]
    Pressure,
    /// The face traction: the water's force on the face over its length
    /// ([`Gauge::traction_value`]).
    Traction,
}

/// The inward normal's sign of a gauge at body-frame `local_y` (m): +1 on
/// the bottom, -1 on the top (see [`Gauge::inward`]).
pub(crate) fn inward_of(local_y: f32) -> f32 {
    if local_y < 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Radius, in `l0`, of the particles a point reading averages.
pub const GAUGE_RADIUS: f32 = 0.75;
/// Most particles one gauge averages (point reading and face together).
pub const GAUGE_PARTICLES: usize = 24;
/// Layers behind a face's row that its traction reading can add (at the
/// paper's radius `re = 2.1 l0` one: only the row and the layer behind it
/// reach water beyond the row; two up to `re = 3 l0`).
pub const TRACTION_BEHIND: usize = 2;
/// No particle in [`Gauge::behind`].
pub const NO_PARTICLE: u16 = u16::MAX;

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
    /// The transducer's input after the last step, before the low-pass
    /// (Pa): the face average of the particles' pressures, or the face
    /// traction (see [`Sensor`]). Lets a caller apply another bandwidth to
    /// the same run.
    pub face_value: f32,
    /// Transducer reading after the last step (Pa).
    pub reading: f32,
    /// The layers behind the face's row that the traction reading adds:
    /// `behind[l * GAUGE_PARTICLES + c]` is the particle `l + 1` layers
    /// inwards of the row's particle `c` (of `face_particles`), as an offset
    /// from the body's first particle; [`NO_PARTICLE`] where there is none.
    pub behind: [u16; TRACTION_BEHIND * GAUGE_PARTICLES],
    /// Face traction after the last step (Pa), whatever the sensor.
    pub traction_value: f32,
    /// Traction of the point's columns after the last step (Pa): the load
    /// on the one or two particle columns nearest the point, unfiltered.
    pub point_traction: f32,
    /// Largest `point_traction` so far (Pa): the raw one-particle load.
    pub point_traction_max: f32,
    /// What the transducer reads: [`Sensor::Pressure`] or [`Sensor::Traction`].
    pub sensor: Sensor,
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
        if self.point_traction > self.point_traction_max {
            self.point_traction_max = self.point_traction;
        }
        let x = match self.sensor {
            Sensor::Pressure => f,
            Sensor::Traction => self.traction_value,
        };
        self.face_value = x;
        self.reading = low_pass(self.reading, x, dt, self.tau);
        if self.reading > self.reading_max {
            self.reading_max = self.reading;
            self.reading_t_max = time;
        }
    }

    /// +1 when the gauge is on the body's bottom (`local_y < 0`: the water
    /// presses along +y of the body frame), -1 on its top.
    pub fn inward(&self) -> f32 {
        inward_of(self.local_y)
    }

    /// The face traction and the point's (Pa, see [`Gauge::point_traction`])
    /// of the pressures `parts.p` at the particles'
    /// present positions, for a body at `angle` (rad): `sum_k w_k (-l0 n.
    /// <grad P>_k)` over the face's columns (its row and [`Gauge::behind`]),
    /// `w_k` the column's weight, `n` the face's inward
    /// normal, the gradient (4) in `form` over the neighbours that are not of
    /// this body and lie beyond the face's row (the water on its side).
    pub(crate) fn face_traction<const N: usize>(
        &self,
        grid: &Grid<N>,
        parts: &Particles<N>,
        pmin: &[f32],
        (angle, start): (f32, usize),
        (re, n0, l0): (f32, f32, f32),
        form: GradientForm,
    ) -> (f32, f32) {
        let columns = self.face_count as usize;
        if columns == 0 {
            return (0.0, 0.0);
        }
        // Inward normal: the body's y axis, signed by the face's side.
        let inward = self.inward();
        let (nx, ny) = (-sinf(angle) * inward, cosf(angle) * inward);
        let row = self.face_particles[0] as usize;
        let (rx, ry) = (parts.x[row], parts.y[row]);
        let body = self.body as u8;
        let outside = |j: usize| {
            let own = parts.kind[j] == Kind::Rigid && parts.body[j] == body;
            let beyond = (parts.x[j] - rx) * nx + (parts.y[j] - ry) * ny < 0.0;
            parts.active(j) && parts.kind[j].in_pressure_terms() && !own && beyond
        };
        let load = |i: usize| {
            let (gx, gy) = operators::gradient(
                grid, &parts.x, &parts.y, &parts.p, pmin, i, re, n0, form, outside,
            );
            -l0 * (gx * nx + gy * ny)
        };
        let (mut t, mut point, mut at_point) = (0.0f32, 0.0f32, 0u32);
        for c in 0..columns {
            // A column's load, summed from the row inwards.
            let i = self.face_particles[c];
            let mut column = load(i as usize);
            for l in 0..TRACTION_BEHIND {
                let k = self.behind[l * GAUGE_PARTICLES + c];
                if k != NO_PARTICLE {
                    column += load(start + k as usize);
                }
            }
            t += self.face_weights[c] * column;
            if self.particles[..self.count as usize].contains(&i) {
                point += column;
                at_point += 1;
            }
        }
        let point = if at_point > 0 {
            point / at_point as f32
        } else {
            0.0
        };
        (t, point)
    }
}
