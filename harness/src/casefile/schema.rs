//! The case file's schema: one struct per TOML table, every key required
//! and unknown keys rejected (`deny_unknown_fields`), and the translation
//! of a file into the core's cases ([`PlateCase`], [`BlockCase`],
//! [`DamBreakCase`], [`HydrostaticCase`]).

use mps_core::cases::{
    BlockCase, DamBreakCase, HydrostaticCase, Packing, PlateCase, Tank, WedgeCase,
};
use mps_core::config::{Collision, GradientForm, PpeOperator, Source, SurfaceTest};
use mps_core::{Config, LinearSolverKind};
use serde::Deserialize;
use std::path::PathBuf;

/// Largest incident angle accepted (degrees), in case files and on the
/// command line.
pub const MAX_ANGLE_DEG: f32 = 45.0;

/// `[case]`: what the file is.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseMeta {
    /// `"block"` or `"plate"`.
    pub kind: String,
    /// One line shown by `harness list`.
    pub description: String,
}

/// `[numerics]`: the numerical parameters of [`Config`].
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Initial particle spacing `l0` (m).
    pub l0_m: f32,
    /// Kernel radius for number density, gradient, viscosity (in `l0`).
    pub re_small_l0: f32,
    /// Kernel radius of the PPE Laplacian (in `l0`).
    pub re_lap_l0: f32,
    /// Free-surface threshold of eq. (19) (dimensionless).
    pub beta: f32,
    /// Courant number of eq. (20) (dimensionless).
    pub courant: f32,
    /// Largest time step (s).
    pub dt_max_s: f32,
    /// `"pcg_coarse"`, `"pcg"`, `"pcg_sgs"` or `"jacobi"`.
    pub linear_solver: SolverName,
    /// Relative-residual tolerance of the PPE solve (dimensionless).
    pub tolerance: f32,
    /// Iteration cap of the PPE solve (count).
    pub max_iterations: u32,
    /// Stop with an error when the PPE solve does not converge.
    pub require_convergence: bool,
    /// `"pairwise"`, `"stabilised"` or `"printed"`.
    pub gradient: GradientName,
    /// Clamp negative pressures to 0 after each solve.
    pub clamp_negative_pressure: bool,
    /// `"density"` or `"mixed"`.
    pub ppe_source: SourceName,
    /// Relaxation coefficient of the PPE source (dimensionless).
    pub relaxation: f32,
    /// Artificial compressibility (1/Pa).
    pub compressibility_per_pa: f32,
    /// Whether the collision model is on.
    pub collision: bool,
    /// Collision distance (in `l0`).
    pub collision_distance_l0: f32,
    /// Collision restitution coefficient (dimensionless).
    pub collision_restitution: f32,
    /// `"number_density"` (eq. (19) alone), `"distribution"` or `"enclosure"`.
    pub surface_test: SurfaceName,
    /// Threshold of the neighbour-distribution test (in `l0`).
    pub surface_threshold_l0: f32,
    /// `"laplacian"` (eq. (6)) or `"projection"`.
    pub ppe_operator: OperatorName,
    /// Weight of the Laplacian in the projection operator (dimensionless).
    pub projection_blend: f32,
    /// Whether wall particles may be free-surface particles (eq. (19)).
    pub wall_surface: bool,
    /// Courant number of the bodies' speed (dimensionless, 0 = none).
    pub body_courant: f32,
    /// Courant number of the contact point while a body wets (0 = none).
    pub contact_courant: f32,
    /// Relaxation time of the divergence source's density term (s, 0 = per step).
    pub density_time_s: f32,
}

/// PPE operator names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OperatorName {
    /// The Laplacian model (6).
    Laplacian,
    /// The blended discrete projection.
    Projection,
}

/// Free-surface test names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceName {
    /// Eq. (19) alone.
    NumberDensity,
    /// Eq. (19) confirmed by the neighbour-distribution test.
    Distribution,
    /// Eq. (19) confirmed by an empty quarter-plane around the particle.
    Enclosure,
}

/// Start lattice names (`[fluid] lattice` of a block file).
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LatticeName {
    /// `(i l0, j l0)`.
    Square,
    /// The core's `TriangularPool`.
    Triangular,
}

/// PPE linear solver names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SolverName {
    /// Preconditioned conjugate gradients.
    Pcg,
    /// Jacobi iteration.
    Jacobi,
    /// Conjugate gradients with a symmetric Gauss-Seidel preconditioner.
    #[serde(rename = "pcg_sgs")]
    PcgSgs,
    /// Conjugate gradients with the two-level (coarse-grid) preconditioner.
    #[serde(rename = "pcg_coarse")]
    PcgCoarse,
}

/// Gradient form names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum GradientName {
    /// Koshizuka & Oka's stabilised form.
    Stabilised,
    /// Eq. (4) as printed.
    Printed,
    /// The pairwise-antisymmetric form `(P_i + P_j)`.
    Pairwise,
}

/// PPE source names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SourceName {
    /// Eq. (9) as printed.
    Density,
    /// Tanaka & Masunaga's mixed source.
    Mixed,
    /// Velocity divergence with a calibrated density term.
    Divergence,
}

/// `[physics]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Water density (kg/m^3).
    pub water_density_kg_m3: f32,
    /// Gravity, x (m/s^2).
    pub gravity_x_m_s2: f32,
    /// Gravity, y (m/s^2).
    pub gravity_y_m_s2: f32,
    /// Kinematic viscosity (m^2/s).
    pub viscosity_m2_s: f32,
}

/// `[tank]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TankFile {
    /// Inner width (in `l0`).
    pub inner_width_l0: u32,
    /// Side wall height above the bottom (in `l0`).
    pub side_height_l0: u32,
    /// Wall layers (count).
    pub wall_layers: u32,
    /// Dummy layers (count).
    pub dummy_layers: u32,
}

/// `[fluid]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidFile {
    /// Fluid columns (particles along x).
    pub nx: u32,
    /// Fluid rows (particles along y).
    pub ny: u32,
}

/// `[fluid]` of a block file: the water's size and its start lattice.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockFluidFile {
    /// Fluid columns (the water's width in `l0`).
    pub nx: u32,
    /// Fluid rows (the water's depth in `l0`).
    pub ny: u32,
    /// Start lattice of the water and the tank.
    pub lattice: LatticeName,
}

/// `[output]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Simulated end time (s).
    pub end_time_s: f64,
    /// Interval of the VTK snapshots (s).
    pub output_interval_s: f64,
    /// Keep an unhealthy run going instead of stopping it with an error
    /// ([`crate::run::health`]).
    pub allow_unhealthy: bool,
}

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
}

/// `[sweep]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Angles of `harness sweep plate` (degrees).
    pub angles_deg: Vec<f32>,
}

/// `[block]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockBody {
    /// Particles along x (count).
    pub nx: u16,
    /// Particles along y (count).
    pub ny: u16,
    /// Densities run by `harness block all` and `harness run` (kg/m^3).
    pub densities_kg_m3: Vec<f32>,
    /// Gap between the water surface and the block's bottom (m).
    pub gap_m: f32,
    /// Domain above the tank walls (m).
    pub headroom_m: f32,
}

/// `[analysis]` of the block file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockAnalysisFile {
    /// The impact window closes when the block's bottom row comes this close
    /// to the tank's innermost floor layer (in `l0`).
    pub floor_clearance_l0: f32,
    /// At the end, a block whose bottom row is within this distance of the
    /// innermost floor layer has hit the bottom (in `l0`).
    pub bottom_contact_l0: f32,
}

/// A whole plate file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlateFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// `[numerics]`.
    pub numerics: Numerics,
    /// `[physics]`.
    pub physics: Physics,
    /// `[tank]`.
    pub tank: TankFile,
    /// `[fluid]`.
    pub fluid: FluidFile,
    /// `[plate]`.
    pub plate: PlateBody,
    /// `[output]`.
    pub output: OutputFile,
    /// `[sweep]`.
    pub sweep: SweepFile,
}

/// A whole block file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// `[numerics]`.
    pub numerics: Numerics,
    /// `[physics]`.
    pub physics: Physics,
    /// `[tank]`.
    pub tank: TankFile,
    /// `[fluid]`.
    pub fluid: BlockFluidFile,
    /// `[block]`.
    pub block: BlockBody,
    /// `[analysis]`.
    pub analysis: BlockAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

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
#[serde(deny_unknown_fields)]
pub struct WedgeFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// `[numerics]`.
    pub numerics: Numerics,
    /// `[physics]`.
    pub physics: Physics,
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
            Self::face_particles(self.wedge.half_width_m, self.numerics.l0_m, deadrise_deg);
        WedgeCase {
            config: self.numerics.config(&self.physics),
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

/// Run settings of a case file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Simulated end time (s).
    pub end_time: f64,
    /// Interval of the VTK snapshots (s).
    pub output_interval: f64,
    /// Whether an unhealthy run keeps going (see [`crate::run::health`]).
    pub allow_unhealthy: bool,
}

/// Thresholds of the block analysis (in `l0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockAnalysis {
    /// See [`BlockAnalysisFile::floor_clearance_l0`].
    pub floor_clearance_l0: f32,
    /// See [`BlockAnalysisFile::bottom_contact_l0`].
    pub bottom_contact_l0: f32,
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

/// A loaded block file.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockSpec {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed file.
    pub file: BlockFile,
    /// The core's case at the file's first density.
    pub case: BlockCase,
    /// End time and output interval.
    pub settings: RunSettings,
    /// Analysis thresholds.
    pub analysis: BlockAnalysis,
}

/// Any loaded case file.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseSpec {
    /// A plate file.
    Plate(PlateSpec),
    /// A block file.
    Block(BlockSpec),
    /// A dam-break file (validation).
    DamBreak(DamBreakSpec),
    /// A still-water file (validation).
    Hydrostatic(HydrostaticSpec),
    /// A wedge file (the wedge benchmark).
    Wedge(WedgeSpec),
}

impl CaseSpec {
    /// The `case.kind` of the file.
    pub fn kind(&self) -> &'static str {
        match self {
            CaseSpec::Plate(_) => "plate",
            CaseSpec::Block(_) => "block",
            CaseSpec::DamBreak(_) => "dambreak",
            CaseSpec::Hydrostatic(_) => "hydrostatic",
            CaseSpec::Wedge(_) => "wedge",
        }
    }
}

/// `[column]` of the dam-break file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ColumnFile {
    /// Column width in particles (count); `a = width l0`, height `2a`.
    pub width: u32,
    /// Tank inner length in column widths (count).
    pub tank_widths: u32,
}

/// `[tank]` of the validation files: only the layers (the builders size it).
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LayersFile {
    /// Wall layers (count).
    pub wall_layers: u32,
    /// Dummy layers (count).
    pub dummy_layers: u32,
}

/// `[analysis]` of the dam-break file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DamBreakAnalysisFile {
    /// Fluid particles closer than this to the floor's wall layer count for the front (in `l0`).
    pub front_band_l0: f32,
    /// Added to the largest x of those particles to give the front `z` (in `l0`).
    pub front_offset_l0: f32,
    /// The RMS deviation uses the data points with `T <=` this (dimensionless).
    pub compare_t_max: f64,
}

/// A whole dam-break file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DamBreakFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// `[numerics]`.
    pub numerics: Numerics,
    /// `[physics]`.
    pub physics: Physics,
    /// `[column]`.
    pub column: ColumnFile,
    /// `[tank]`.
    pub tank: LayersFile,
    /// `[analysis]`.
    pub analysis: DamBreakAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

/// `[water]` of the still-water file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WaterFile {
    /// Water columns (count), also the tank's inner width.
    pub width: u32,
    /// Water rows (count).
    pub depth: u32,
}

/// `[analysis]` of the still-water file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticAnalysisFile {
    /// Pressures are averaged from this time to the end time (s).
    pub average_from_s: f64,
}

/// A whole still-water file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// `[numerics]`.
    pub numerics: Numerics,
    /// `[physics]`.
    pub physics: Physics,
    /// `[water]`.
    pub water: WaterFile,
    /// `[tank]`.
    pub tank: LayersFile,
    /// `[analysis]`.
    pub analysis: HydrostaticAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

/// A loaded dam-break file.
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakSpec {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed file.
    pub file: DamBreakFile,
    /// The core's case.
    pub case: DamBreakCase,
    /// End time and output interval.
    pub settings: RunSettings,
}

/// A loaded still-water file.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticSpec {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed file.
    pub file: HydrostaticFile,
    /// The core's case.
    pub case: HydrostaticCase,
    /// End time and output interval.
    pub settings: RunSettings,
}

impl DamBreakFile {
    /// The core's case.
    pub fn case(&self) -> DamBreakCase {
        DamBreakCase {
            config: self.numerics.config(&self.physics),
            width: self.column.width,
            tank_widths: self.column.tank_widths,
            wall_layers: self.tank.wall_layers,
            dummy_layers: self.tank.dummy_layers,
        }
    }
}

impl HydrostaticFile {
    /// The core's case.
    pub fn case(&self) -> HydrostaticCase {
        HydrostaticCase {
            config: self.numerics.config(&self.physics),
            width: self.water.width,
            depth: self.water.depth,
            wall_layers: self.tank.wall_layers,
            dummy_layers: self.tank.dummy_layers,
        }
    }
}

impl Numerics {
    /// The core configuration (its `domain` is left at the default: the
    /// builders set it from the tank).
    pub fn config(&self, p: &Physics) -> Config {
        Config {
            l0: self.l0_m,
            re_small: self.re_small_l0,
            re_lap: self.re_lap_l0,
            beta: self.beta,
            courant: self.courant,
            dt_max: self.dt_max_s,
            rho: p.water_density_kg_m3,
            gx: p.gravity_x_m_s2,
            gy: p.gravity_y_m_s2,
            nu: p.viscosity_m2_s,
            gradient: match self.gradient {
                GradientName::Stabilised => GradientForm::Stabilised,
                GradientName::Printed => GradientForm::Printed,
                GradientName::Pairwise => GradientForm::Pairwise,
            },
            clamp_negative: self.clamp_negative_pressure,
            solver: match self.linear_solver {
                SolverName::Pcg => LinearSolverKind::Pcg,
                SolverName::Jacobi => LinearSolverKind::Jacobi,
                SolverName::PcgSgs => LinearSolverKind::PcgSgs,
                SolverName::PcgCoarse => LinearSolverKind::PcgCoarse,
            },
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
            require_convergence: self.require_convergence,
            source: match self.ppe_source {
                SourceName::Density => Source::Density,
                SourceName::Mixed => Source::Mixed,
                SourceName::Divergence => Source::Divergence,
            },
            relaxation: self.relaxation,
            compressibility: self.compressibility_per_pa,
            collision: if self.collision {
                Some(Collision {
                    distance: self.collision_distance_l0,
                    restitution: self.collision_restitution,
                })
            } else {
                None
            },
            surface: match self.surface_test {
                SurfaceName::NumberDensity => SurfaceTest::NumberDensity,
                SurfaceName::Distribution => SurfaceTest::Distribution {
                    threshold: self.surface_threshold_l0,
                },
                SurfaceName::Enclosure => SurfaceTest::Enclosure,
            },
            operator: match self.ppe_operator {
                OperatorName::Laplacian => PpeOperator::Laplacian,
                OperatorName::Projection => PpeOperator::Projection {
                    blend: self.projection_blend,
                },
            },
            wall_surface: self.wall_surface,
            body_courant: self.body_courant,
            contact_courant: self.contact_courant,
            density_time: self.density_time_s,
            shifting: None,
            domain: Config::default().domain,
        }
    }
}

impl TankFile {
    fn tank(&self) -> Tank {
        Tank {
            inner_width: self.inner_width_l0,
            side_height: self.side_height_l0,
            wall_layers: self.wall_layers,
            dummy_layers: self.dummy_layers,
        }
    }
}

impl PlateFile {
    /// The core's case at `angle_deg`.
    pub fn case_at(&self, angle_deg: f32) -> PlateCase {
        PlateCase {
            config: self.numerics.config(&self.physics),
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
            headroom: self.plate.headroom_m,
        }
    }
}

impl BlockFile {
    /// The core's case at `density` (kg/m^3).
    pub fn case_at(&self, density: f32) -> BlockCase {
        BlockCase {
            config: self.numerics.config(&self.physics),
            tank: self.tank.tank(),
            fluid_nx: self.fluid.nx,
            fluid_ny: self.fluid.ny,
            block_nx: self.block.nx,
            block_ny: self.block.ny,
            density,
            gap: self.block.gap_m,
            headroom: self.block.headroom_m,
            packing: match self.fluid.lattice {
                LatticeName::Square => Packing::Square,
                LatticeName::Triangular => Packing::Triangular,
            },
        }
    }
}
