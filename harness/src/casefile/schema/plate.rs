//! The plate file (`kind = "plate"`): its tables and the core's `PlateCase` from them.

use super::*;

/// `[plate]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlateBody {
    /// Particles along the plate (count).
    pub nx: u16,
    /// Particles across the plate (count).
    pub ny: u16,
    /// Incident angle (degrees).
    pub angle_deg: f32,
    /// Entry speed, downwards (m/s).
    pub velocity_m_s: f32,
    /// Gap between the water surface and the plate's lowest particle (m).
    pub gap_m: f32,
    /// Domain above the plate's top (m).
    pub headroom_m: f32,
    /// Gauge positions along the bottom, from the centre (m).
    pub gauges_m: [f32; 3],
    /// Sensing face of the transducer reading (m).
    pub sensor_face_m: f32,
    /// Time constant of the transducer reading (s).
    pub sensor_time_constant_s: f32,
    /// What the transducer reads: "traction" (the water's force on the
    /// face) or "pressure" (the face's particle pressures); left out:
    /// "traction", as `PlateCase::paper`.
    #[serde(default)]
    pub sensor: Option<mps_core::gauge::Sensor>,
}

/// `[sweep]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Angles of `harness sweep plate` (degrees).
    pub angles_deg: Vec<f32>,
}

/// A whole plate file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
// Top-level tables are checked by the loader (the solver\'s are `Config`\'s).
pub struct PlateFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// The solver's tables (`[kernel]`, `[time]`, `[physics]`, `[surface]`,
    /// `[pressure]`, `[linear_solver]`, `[collision]`, `[shifting]`): read
    /// into the core's [`Config`] by [`crate::casefile::load`].
    #[serde(skip)]
    pub config: Config,
    /// `[tank]`.
    pub tank: TankFile,
    /// `[fluid]`.
    pub fluid: LatticeFluidFile,
    /// `[plate]`.
    pub plate: PlateBody,
    /// `[output]`.
    pub output: OutputFile,
    /// `[sweep]`.
    pub sweep: SweepFile,
}

/// A loaded plate file.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateSpec {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text (for locating keys in error messages).
    pub text: String,
    /// The parsed file.
    pub file: PlateFile,
    /// The core's case at the file's angle.
    pub case: PlateCase,
    /// End time and output interval.
    pub settings: RunSettings,
}

impl PlateFile {
    /// The core's case at `angle_deg`.
    pub fn case_at(&self, angle_deg: f32) -> PlateCase {
        PlateCase {
            config: self.config,
            tank: self.tank.tank(),
            fluid_nx: self.fluid.nx,
            fluid_ny: self.fluid.ny,
            plate_nx: self.plate.nx,
            plate_ny: self.plate.ny,
            angle_deg,
            velocity: self.plate.velocity_m_s,
            gap: self.plate.gap_m,
            gauges: self.plate.gauges_m,
            sensor_face: self.plate.sensor_face_m,
            sensor_tau: self.plate.sensor_time_constant_s,
            sensor: self
                .plate
                .sensor
                .unwrap_or(PlateCase::paper(self.plate.angle_deg).sensor),
            headroom: self.plate.headroom_m,
            packing: self.fluid.packing(),
        }
    }
}
