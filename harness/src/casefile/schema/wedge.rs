//! The wedge file (`kind = "wedge"`): its tables and the core's `WedgeCase` from them.

use super::*;

/// `[wedge]`: the symmetric wedge of the wedge benchmark.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WedgeBody {
    /// Deadrise angle between each face and the horizontal (degrees, in (0, 90)).
    pub deadrise_deg: f32,
    /// Half-width of the wedge at its chines (m): the faces carry
    /// `round(half_width / (l0 cos beta))` particles.
    pub half_width_m: f32,
    /// Particle layers across each face's wall (count).
    pub layers: u16,
    /// Entry speed, downwards, held constant (m/s).
    pub velocity_m_s: f32,
    /// Gap between the water surface and the keel (m).
    pub gap_m: f32,
    /// Domain above the wedge's top (m).
    pub headroom_m: f32,
}

/// `[analysis]` of the wedge file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WedgeAnalysisFile {
    /// The instants of the pressure distribution, as Wagner's wetted
    /// half-width `pi V t / (2 tan beta)` over the wedge's half-width
    /// (dimensionless, in (0, 1)).
    pub instants_wetted_fraction: Vec<f64>,
    /// The run ends when Wagner's wetted half-width reaches this fraction of
    /// the wedge's half-width (dimensionless, in (0, 1]).
    pub end_wetted_fraction: f64,
    /// Half-width of the window around each instant over which the
    /// distribution is averaged in the similarity variable `x / (V t)`, as a
    /// fraction of the instant's time (dimensionless, in [0, 0.5)).
    pub average_fraction: f64,
    /// Width of the bins along the face in which the surface particles'
    /// pressures are averaged (in `l0`).
    pub bin_l0: f64,
}

/// `[output]` of the wedge file: the end time follows from the angle
/// ([`WedgeAnalysisFile::end_wetted_fraction`]).
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WedgeOutputFile {
    /// Interval of the VTK snapshots (s).
    pub output_interval_s: f64,
    /// Keep an unhealthy run going ([`crate::run::health`]).
    pub allow_unhealthy: bool,
}

/// A whole wedge file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
// Top-level tables are checked by the loader (the solver\'s are `Config`\'s).
pub struct WedgeFile {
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
    pub fluid: FluidFile,
    /// `[wedge]`.
    pub wedge: WedgeBody,
    /// `[analysis]`.
    pub analysis: WedgeAnalysisFile,
    /// `[output]`.
    pub output: WedgeOutputFile,
}

impl WedgeFile {
    /// The core's case at `deadrise_deg`: the face particles from the
    /// half-width (the outer row's last cell reaches it).
    pub fn case_at(&self, deadrise_deg: f32) -> WedgeCase {
        let face_particles =
            Self::face_particles(self.wedge.half_width_m, self.config.kernel.l0, deadrise_deg);
        WedgeCase {
            config: self.config,
            tank: self.tank.tank(),
            fluid_nx: self.fluid.nx,
            fluid_ny: self.fluid.ny,
            deadrise_deg,
            face_particles,
            layers: self.wedge.layers,
            velocity: self.wedge.velocity_m_s,
            gap: self.wedge.gap_m,
            headroom: self.wedge.headroom_m,
        }
    }

    /// Particles along each face for a wedge `half_width` (m) wide at the
    /// chines at spacing `l0` (the outer row's last cell reaches it; 0 when
    /// none fits).
    pub fn face_particles(half_width: f32, l0: f32, deadrise_deg: f32) -> u16 {
        let b = deadrise_deg.to_radians();
        let n = (half_width - 0.5 * l0 * b.sin()) / (l0 * b.cos());
        if n.is_finite() && (0.5..65_535.0).contains(&n) {
            n.round() as u16
        } else {
            0
        }
    }

    /// When the keel meets the still surface (s from the start).
    pub fn contact_time(c: &WedgeCase) -> f64 {
        c.gap as f64 / c.velocity as f64
    }

    /// The time (s from the start) at which Wagner's wetted half-width is
    /// `fraction` of the wedge's half-width.
    pub fn time_at(c: &WedgeCase, fraction: f64) -> f64 {
        let tb = (c.deadrise_deg as f64).to_radians().tan();
        Self::contact_time(c)
            + fraction * c.half_width() as f64 * 2.0 * tb
                / (std::f64::consts::PI * c.velocity as f64)
    }

    /// The run settings at the case's angle.
    pub fn settings(&self, c: &WedgeCase) -> RunSettings {
        RunSettings {
            end_time: Self::time_at(c, self.analysis.end_wetted_fraction),
            output_interval: self.output.output_interval_s,
            allow_unhealthy: self.output.allow_unhealthy,
        }
    }
}

/// A loaded wedge file.
#[derive(Debug, Clone, PartialEq)]
pub struct WedgeSpec {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed file.
    pub file: WedgeFile,
    /// The core's case at the file's deadrise.
    pub case: WedgeCase,
    /// End time (at the file's deadrise) and output interval.
    pub settings: RunSettings,
}
