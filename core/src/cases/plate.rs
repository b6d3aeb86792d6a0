//! The forced entry of a flat plate (section 4.2): [`PlateCase`], [`build_plate`].

use super::*;

/// The forced entry of a flat plate (section 4.2, Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PlateCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Plate particles along its length.
    pub plate_nx: u16,
    /// Plate particles across its thickness.
    pub plate_ny: u16,
    /// Incident angle (degrees), held constant. The plate is turned
    /// clockwise by it (its right end lower), which matches the sign of the
    /// paper's Table 2.
    pub angle_deg: f32,
    /// Entry speed `U` (m/s), downwards, held constant.
    pub velocity: f32,
    /// Clear gap between the water surface and the plate's lowest particle
    /// (m): that particle is at `top fluid row + l0 + gap`.
    pub gap: f32,
    /// Gauge positions along the plate's bottom, from its centre (m).
    pub gauges: [f32; 3],
    /// Sensing face of each gauge's transducer reading (m), see
    /// [`crate::gauge`]: 5 mm, the face of a miniature tank-test transducer.
    pub sensor_face: f32,
    /// Time constant of the transducer reading (s): 0.1 ms, a 1.6 kHz
    /// bandwidth, well inside what a 10-50 kHz tank-test acquisition records.
    pub sensor_tau: f32,
    /// What each transducer reads ([`crate::gauge::Sensor`]): the face
    /// traction, whose reading does not rise as the step falls (the
    /// particles' pressures do; docs/impact-physics.md).
    pub sensor: crate::gauge::Sensor,
    /// Domain above the plate's top (m).
    pub headroom: f32,
    /// Start lattice of the water and the tank.
    pub packing: Packing,
}

water_and_body!(
    PlateCase(plate_nx, plate_ny),
    /// Builds the plate entry into `s` (which is reset). Gauges 0, 1, 2 are at
    /// `gauges[0..3]` along the plate's bottom.
    fn build_plate,
    /// The paper's layout on the square lattice (walls as high as the
    /// water): 10 000 fluid + 1232 wall + 300 plate = 11 532 particles.
    fn paper_square(angle_deg: f32), side walls 100
);

impl PlateCase {
    /// The plate's own parameters, before the layout's: its angle and speed.
    fn check(&self) -> Result<(), Error> {
        let a = self.angle_deg;
        let angle_ok = a.is_finite() && (0.0..=45.0).contains(&a);
        require(angle_ok, Param::AngleDeg, "must be in [0, 45] degrees")?;
        require_positive(self.velocity, Param::Velocity)
    }

    /// The plate, its lowest particle `gap` above the water, turned by the
    /// angle, and its highest point (m).
    fn body(&self, w: &Water) -> (BodySpec, f32) {
        let l0 = self.config.kernel.l0;
        let a = self.angle_deg * (core::f32::consts::PI / 180.0);
        let (sa, ca) = (crate::math::sinf(a), crate::math::cosf(a));
        let (hx, hy) = self.half_size();
        // The plate is turned clockwise by alpha, so its right end is the lower
        // one: the wetting front then runs leftwards and the water under the
        // bottom centre moves to -x, the sign of the paper's Table 2 (u < 0).
        // Lowest particle: the corner (+hx, -hy).
        let low = w.top_fluid + l0 + self.gap;
        let cy = low + hx * sa + hy * ca;
        let high = cy + hx * sa + hy * ca;
        let size = (self.plate_nx, self.plate_ny);
        let plate = BodySpec::rectangle(w.centre(), cy, size, -a, entry(self.velocity));
        (plate, high)
    }

    /// The transducers at `gauges` along the plate's bottom.
    fn gauges(&self) -> Gauges {
        Gauges::Transducers {
            xs: self.gauges,
            y: -self.half_size().1,
            face: self.sensor_face,
            tau: self.sensor_tau,
            sensor: self.sensor,
        }
    }

    /// The paper's layout (see the module docs) at `angle_deg` on the
    /// triangular lattice: `l0` = 1 mm, 10 cm x 10 cm of water (93 x 107
    /// rows, 9898 particles), U = 0.786 m/s, a 3 cm gap, gauges at the
    /// centre and +-L (L = 2 cm). Side walls of 108 `l0` (116 rows) give
    /// 9898 fluid + 1330 wall + 300 plate = 11 528 particles, the nearest
    /// this lattice comes to the paper's 11 532 (a wall row is 8).
    pub fn paper(angle_deg: f32) -> PlateCase {
        let config = super::case_config(0.001, 5.0e-4);
        PlateCase {
            config,
            tank: Tank {
                inner_width: 100,
                // 116 rows of the triangular lattice, 9 above the water.
                side_height: 108,
                wall_layers: 4,
                dummy_layers: 0,
            },
            fluid_nx: 100,
            fluid_ny: 100,
            plate_nx: 60,
            plate_ny: 5,
            angle_deg,
            velocity: 0.786,
            gap: 0.03,
            gauges: [-0.02, 0.0, 0.02],
            sensor_face: 0.005,
            sensor_tau: 1.0e-4,
            sensor: crate::gauge::Sensor::Traction,
            headroom: 0.01,
            packing: Packing::Triangular,
        }
    }
}
