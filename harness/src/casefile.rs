//! Case files (`cases/*.toml`): their schema, parsing with file/line/key
//! error messages, and their translation into the core's
//! [`BlockCase`] and [`PlateCase`].
//!
//! Every key is required (a missing key is an error, never a silent
//! default) and unknown keys are rejected, so that a typo cannot go unseen.
//! Keys carry their unit as a suffix (`_m`, `_s`, `_kg_m3`, `_l0` for
//! multiples of the particle spacing, ...); dimensionless keys have none.

use crate::error::HarnessError;
use mps_core::cases::{BlockCase, DamBreakCase, HydrostaticCase, PlateCase, Tank};
use mps_core::config::{Collision, GradientForm, PpeOperator, Source, SurfaceTest};
use mps_core::{Config, LinearSolverKind};
use serde::Deserialize;
use std::path::{Path, PathBuf};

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
    /// `"number_density"` (eq. (19) alone) or `"distribution"`.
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

/// `[output]`.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Simulated end time (s).
    pub end_time_s: f64,
    /// Interval of the VTK snapshots (s).
    pub output_interval_s: f64,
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
    pub fluid: FluidFile,
    /// `[block]`.
    pub block: BlockBody,
    /// `[analysis]`.
    pub analysis: BlockAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

/// Run settings of a case file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Simulated end time (s).
    pub end_time: f64,
    /// Interval of the VTK snapshots (s).
    pub output_interval: f64,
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
}

impl CaseSpec {
    /// The `case.kind` of the file.
    pub fn kind(&self) -> &'static str {
        match self {
            CaseSpec::Plate(_) => "plate",
            CaseSpec::Block(_) => "block",
            CaseSpec::DamBreak(_) => "dambreak",
            CaseSpec::Hydrostatic(_) => "hydrostatic",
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

/// Particles of a dam-break case: (fluid, tank).
pub fn dam_break_particles(c: &DamBreakCase) -> (u64, u64) {
    let (f, t, _) = needed_particles(&c.tank(), c.width, c.width.saturating_mul(2), 0, 0);
    (f, t)
}

/// Particles of a still-water case: (fluid, tank).
pub fn hydrostatic_particles(c: &HydrostaticCase) -> (u64, u64) {
    let (f, t, _) = needed_particles(&c.tank(), c.width, c.depth, 0, 0);
    (f, t)
}

fn check_validation_case(
    path: &Path,
    text: &str,
    cfg: &Config,
    need: u64,
    table: &str,
) -> Result<(), HarnessError> {
    cfg.validate()
        .map_err(|e| core_error(path, text, table, &e, None))?;
    let cap = crate::sizes::LARGEST;
    if need > cap as u64 {
        return Err(HarnessError::input(format!(
            "{}:{}: [{table}]/[tank]: {need} particles exceed the largest compiled capacity {cap} (harness::sizes)",
            path.display(),
            find_table_line(text, table).unwrap_or(1)
        )));
    }
    Ok(())
}

fn load_dam_break(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: DamBreakFile =
        toml::from_str(&text).map_err(|e| toml_error(path, &text, &e, false))?;
    let settings = settings(path, &text, &file.output)?;
    let c = &file.column;
    if c.width < 2 {
        return Err(key_error(path, &text, "column", "width", "must be >= 2"));
    }
    if c.tank_widths < 2 {
        return Err(key_error(
            path,
            &text,
            "column",
            "tank_widths",
            "must be >= 2",
        ));
    }
    if file.tank.wall_layers == 0 {
        return Err(key_error(
            path,
            &text,
            "tank",
            "wall_layers",
            "must be >= 1",
        ));
    }
    let a = &file.analysis;
    for (v, k) in [
        (a.front_band_l0, "front_band_l0"),
        (a.front_offset_l0, "front_offset_l0"),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(key_error(
                path,
                &text,
                "analysis",
                k,
                "must be finite and >= 0",
            ));
        }
    }
    if !(a.front_band_l0 > 0.0) {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "front_band_l0",
            "must be > 0",
        ));
    }
    if !(a.compare_t_max.is_finite() && a.compare_t_max > 0.0) {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "compare_t_max",
            "must be finite and > 0",
        ));
    }
    // The front is compared in Martin & Moyce's variables, T = t sqrt(2g/a)
    // and Z = z/a: they need the column to fall down, along -y.
    if !(file.physics.gravity_y_m_s2 < 0.0) {
        return Err(key_error(
            path,
            &text,
            "physics",
            "gravity_y_m_s2",
            "must be < 0 for the dam break (its front is compared in T = t sqrt(2g/a), with gravity along -y)",
        ));
    }
    let case = file.case();
    let (f, t) = dam_break_particles(&case);
    check_validation_case(path, &text, &case.config, f.saturating_add(t), "column")?;
    Ok(CaseSpec::DamBreak(DamBreakSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
    }))
}

fn load_hydrostatic(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: HydrostaticFile =
        toml::from_str(&text).map_err(|e| toml_error(path, &text, &e, false))?;
    let settings = settings(path, &text, &file.output)?;
    if file.water.width == 0 {
        return Err(key_error(path, &text, "water", "width", "must be >= 1"));
    }
    if file.water.depth < 2 {
        return Err(key_error(path, &text, "water", "depth", "must be >= 2"));
    }
    if file.tank.wall_layers == 0 {
        return Err(key_error(
            path,
            &text,
            "tank",
            "wall_layers",
            "must be >= 1",
        ));
    }
    let a = file.analysis.average_from_s;
    if !(a.is_finite() && a >= 0.0) {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "average_from_s",
            "must be finite and >= 0",
        ));
    }
    if a >= settings.end_time {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "average_from_s",
            "must be before output.end_time_s",
        ));
    }
    let case = file.case();
    let (f, t) = hydrostatic_particles(&case);
    check_validation_case(path, &text, &case.config, f.saturating_add(t), "water")?;
    Ok(CaseSpec::Hydrostatic(HydrostaticSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
    }))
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
            },
            operator: match self.ppe_operator {
                OperatorName::Laplacian => PpeOperator::Laplacian,
                OperatorName::Projection => PpeOperator::Projection {
                    blend: self.projection_blend,
                },
            },
            wall_surface: self.wall_surface,
            body_courant: self.body_courant,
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
        }
    }
}

/// 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

/// The `[table]` header in force at line `line` (1-based), if any.
fn table_at(text: &str, line: usize) -> Option<String> {
    let mut current = None;
    for (k, l) in text.lines().enumerate() {
        if k + 1 > line {
            break;
        }
        let t = strip_comment(l).trim();
        if t.starts_with('[') && t.ends_with(']') {
            current = Some(t.trim_matches(|c| c == '[' || c == ']').trim().to_string());
        }
    }
    current
}

fn strip_comment(l: &str) -> &str {
    // Case files never put '#' inside strings before a comment.
    match l.find('#') {
        Some(i) => &l[..i],
        None => l,
    }
}

/// The key assigned on line `line` (1-based), if that line is `key = ...`.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let t = strip_comment(l);
    let (k, _) = t.split_once('=')?;
    let k = k.trim();
    (!k.is_empty() && !k.starts_with('[')).then(|| k.to_string())
}

/// Line (1-based) of `key` inside `[table]`, if present.
pub fn find_key_line(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (k, l) in text.lines().enumerate() {
        let t = strip_comment(l).trim();
        if t.starts_with('[') && t.ends_with(']') {
            current = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            continue;
        }
        if current == table {
            if let Some((name, _)) = t.split_once('=') {
                if name.trim() == key {
                    return Some(k + 1);
                }
            }
        }
    }
    None
}

/// The line (1-based) of the `[table]` header, if any.
fn find_table_line(text: &str, table: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l.split('#').next().unwrap_or("").trim();
            t.starts_with('[')
                && t.ends_with(']')
                && t.trim_matches(|c| c == '[' || c == ']').trim() == table
        })
        .map(|k| k + 1)
}

/// An error about `table.key` of the file at `path`, with its line: the
/// key's, or its table's when the key is not in the file.
pub fn key_error(path: &Path, text: &str, table: &str, key: &str, reason: &str) -> HarnessError {
    // The key's line; for a key not in the file, its table's header (or
    // line 1 when the table is missing too).
    let line = find_key_line(text, table, key)
        .or_else(|| find_table_line(text, table))
        .unwrap_or(1);
    let loc = format!("{}:{}", path.display(), line);
    HarnessError::input(format!("{loc}: {table}.{key}: {reason}"))
}

/// Turns a TOML syntax error into `file:line:column: reason`, and a schema
/// error (missing, unknown or mistyped key) into `file:line: table.key: reason`.
fn toml_error(path: &Path, text: &str, e: &toml::de::Error, syntax: bool) -> HarnessError {
    let mut msg = e.message().trim().replace('\n', " ");
    if msg.is_empty() {
        // The parser gives no words for some characters (a control
        // character in a comment, a lone carriage return): name them.
        msg = match e
            .span()
            .and_then(|sp| text.get(sp.start..))
            .and_then(|r| r.chars().next())
        {
            Some('\r') => "a carriage return must be followed by a line feed".to_string(),
            Some(c) if c.is_control() => {
                format!("control character U+{:04X} is not allowed", c as u32)
            }
            Some(c) => format!("unexpected character `{c}`"),
            None => "unexpected end of the file".to_string(),
        };
    }
    let Some(span) = e.span() else {
        return HarnessError::input(format!("{}: {msg}", path.display()));
    };
    let line = line_of(text, span.start);
    if syntax {
        let col = span.start
            - text[..span.start.min(text.len())]
                .rfind('\n')
                .map(|i| i + 1)
                .unwrap_or(0)
            + 1;
        return HarnessError::input(format!(
            "{}:{line}:{col}: malformed TOML: {msg}",
            path.display()
        ));
    }
    let table = table_at(text, line);
    let key = key_on_line(text, line);
    let missing = msg
        .strip_prefix("missing field `")
        .and_then(|r| r.split('`').next().map(str::to_string));
    let unknown = msg
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next().map(str::to_string));
    let field = match (missing.or(unknown), table, key) {
        // A missing key is reported on its table's header (or line 1 for
        // a missing table); an unknown key on its own line.
        (Some(m), Some(t), _) if t != m => format!("{t}.{m}"),
        (Some(m), _, _) => m,
        (None, Some(t), Some(k)) => format!("{t}.{k}"),
        (None, None, Some(k)) => k,
        (None, Some(t), None) => format!("[{t}]"),
        (None, None, None) => "(document)".to_string(),
    };
    HarnessError::input(format!("{}:{line}: {field}: {msg}", path.display()))
}

/// Reads and parses a case file of either kind.
pub fn load(path: &Path) -> Result<CaseSpec, HarnessError> {
    let bytes = std::fs::read(path).map_err(|e| {
        HarnessError::input(format!(
            "{}: cannot read the case file: {e}",
            path.display()
        ))
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let ok = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line = b[..ok].iter().filter(|&&c| c == b'\n').count() + 1;
        let col = ok
            - b[..ok]
                .iter()
                .rposition(|&c| c == b'\n')
                .map(|i| i + 1)
                .unwrap_or(0)
            + 1;
        HarnessError::input(format!(
            "{}:{line}:{col}: not UTF-8 text (byte 0x{:02X}); a case file is TOML, which is UTF-8",
            path.display(),
            b[ok]
        ))
    })?;
    let table: toml::Table =
        toml::from_str(&text).map_err(|e| toml_error(path, &text, &e, true))?;
    let kind =
        match table.get("case").and_then(|c| c.get("kind")) {
            Some(toml::Value::String(k)) => k.clone(),
            Some(_) => {
                return Err(key_error(
                    path,
                    &text,
                    "case",
                    "kind",
                    "must be a string (\"block\", \"plate\", \"dambreak\" or \"hydrostatic\")",
                ))
            }
            None => return Err(key_error(
                path,
                &text,
                "case",
                "kind",
                "missing: the case kind (\"block\", \"plate\", \"dambreak\" or \"hydrostatic\")",
            )),
        };
    match kind.as_str() {
        "plate" => {
            let file: PlateFile = toml::from_str(&text).map_err(|e| toml_error(path, &text, &e, false))?;
            let settings = settings(path, &text, &file.output)?;
            let case = file.case_at(file.plate.angle_deg);
            let spec = PlateSpec { path: path.to_path_buf(), text, file, case, settings };
            check_plate(&spec)?;
            Ok(CaseSpec::Plate(spec))
        }
        "block" => {
            let file: BlockFile = toml::from_str(&text).map_err(|e| toml_error(path, &text, &e, false))?;
            let settings = settings(path, &text, &file.output)?;
            if file.block.densities_kg_m3.is_empty() {
                return Err(key_error(path, &text, "block", "densities_kg_m3", "must list at least one density"));
            }
            let analysis = BlockAnalysis {
                floor_clearance_l0: file.analysis.floor_clearance_l0,
                bottom_contact_l0: file.analysis.bottom_contact_l0,
            };
            for (v, k) in [(analysis.floor_clearance_l0, "floor_clearance_l0"), (analysis.bottom_contact_l0, "bottom_contact_l0")] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(key_error(path, &text, "analysis", k, "must be finite and >= 0"));
                }
            }
            let case = file.case_at(file.block.densities_kg_m3[0]);
            let spec = BlockSpec { path: path.to_path_buf(), text, file, case, settings, analysis };
            for &d in &spec.file.block.densities_kg_m3 {
                check_block(&spec, &spec.file.case_at(d), false)?;
            }
            Ok(CaseSpec::Block(spec))
        }
        "dambreak" => load_dam_break(path, text),
        "hydrostatic" => load_hydrostatic(path, text),
        other => Err(key_error(
            path,
            &text,
            "case",
            "kind",
            &format!("unknown case `{other}` (expected \"block\", \"plate\", \"dambreak\" or \"hydrostatic\")"),
        )),
    }
}

fn settings(path: &Path, text: &str, o: &OutputFile) -> Result<RunSettings, HarnessError> {
    if !(o.end_time_s.is_finite() && o.end_time_s > 0.0) {
        return Err(key_error(
            path,
            text,
            "output",
            "end_time_s",
            "must be finite and > 0",
        ));
    }
    if !(o.output_interval_s.is_finite() && o.output_interval_s > 0.0) {
        return Err(key_error(
            path,
            text,
            "output",
            "output_interval_s",
            "must be finite and > 0",
        ));
    }
    Ok(RunSettings {
        end_time: o.end_time_s,
        output_interval: o.output_interval_s,
    })
}

/// The TOML key (`table`, `key`) of a core parameter name.
fn core_key(name: &str, body_table: &str) -> (&'static str, &'static str) {
    let body: &'static str = if body_table == "plate" {
        "plate"
    } else {
        "block"
    };
    match name {
        "l0" => ("numerics", "l0_m"),
        "re_small" => ("numerics", "re_small_l0"),
        "re_lap" => ("numerics", "re_lap_l0"),
        "beta" => ("numerics", "beta"),
        "courant" => ("numerics", "courant"),
        "dt_max" => ("numerics", "dt_max_s"),
        "tolerance" => ("numerics", "tolerance"),
        "max_iterations" => ("numerics", "max_iterations"),
        "relaxation" => ("numerics", "relaxation"),
        "compressibility" => ("numerics", "compressibility_per_pa"),
        "collision.distance" => ("numerics", "collision_distance_l0"),
        "collision.restitution" => ("numerics", "collision_restitution"),
        "body_courant" => ("numerics", "body_courant"),
        "density_time" => ("numerics", "density_time_s"),
        "projection.blend" => ("numerics", "projection_blend"),
        "rho" => ("physics", "water_density_kg_m3"),
        "gx" => ("physics", "gravity_x_m_s2"),
        "gy" => ("physics", "gravity_y_m_s2"),
        "nu" => ("physics", "viscosity_m2_s"),
        "tank.wall_layers" => ("tank", "wall_layers"),
        "tank.inner_width" => ("tank", "inner_width_l0"),
        "fluid_nx" => ("fluid", "nx"),
        "gap" => (body, "gap_m"),
        "headroom" => (body, "headroom_m"),
        "angle_deg" => ("plate", "angle_deg"),
        "velocity" | "body velocity" => ("plate", "velocity_m_s"),
        "density" | "body density" => ("block", "densities_kg_m3"),
        "body size" => (body, "nx"),
        "gauge position" => ("plate", "gauges_m"),
        "gauge face" => ("plate", "sensor_face_m"),
        "gauge time constant" => ("plate", "sensor_time_constant_s"),
        n if n.starts_with("domain.") => ("tank", "side_height_l0"),
        _ => ("", ""),
    }
}

/// Maps an error of the core (validation or builder) to the case file's key.
pub fn core_error(
    path: &Path,
    text: &str,
    body_table: &str,
    e: &mps_core::Error,
    override_note: Option<(&str, &str)>,
) -> HarnessError {
    match *e {
        mps_core::Error::InvalidParameter { name, reason } => {
            if let Some((core_name, what)) = override_note {
                if core_name == name {
                    return HarnessError::input(format!("{what}: {reason} (file {})", path.display()));
                }
            }
            let (t, k) = core_key(name, body_table);
            if t.is_empty() {
                HarnessError::input(format!("{}: `{name}`: {reason}", path.display()))
            } else if name.starts_with("domain.") {
                key_error(path, text, t, k, &format!("the tank and body give an invalid grid domain (`{name}` {reason})"))
            } else {
                key_error(path, text, t, k, reason)
            }
        }
        mps_core::Error::CapacityExceeded { what, capacity } => HarnessError::input(format!(
            "{}:{}: [tank]/[fluid]/[{body_table}]: the layout needs more {what} than the compiled capacity {capacity}",
            path.display(),
            find_table_line(text, "tank").unwrap_or(1)
        )),
        other => HarnessError::input(format!("{}: cannot build the case: {other}", path.display())),
    }
}

/// Particles a layout needs: (fluid, wall + dummy, body).
pub fn needed_particles(
    tank: &Tank,
    fluid_nx: u32,
    fluid_ny: u32,
    body_nx: u16,
    body_ny: u16,
) -> (u64, u64, u64) {
    // The core's count (saturated when it overflows, which every capacity
    // refuses).
    let tank_n = tank.particle_count() as u64;
    (
        fluid_nx as u64 * fluid_ny as u64,
        tank_n,
        body_nx as u64 * body_ny as u64,
    )
}

fn capacity_check(
    path: &Path,
    text: &str,
    body: &str,
    need: (u64, u64, u64),
    capacity: usize,
    alias: &str,
) -> Result<(), HarnessError> {
    let total = need.0.saturating_add(need.1).saturating_add(need.2);
    if total > capacity as u64 {
        return Err(HarnessError::input(format!(
            "{}:{}: fluid.nx*fluid.ny + [tank] + {body}.nx*{body}.ny: {total} particles ({} fluid + {} wall/dummy + {} body) exceed the compiled capacity {capacity} of mps_core::{alias}",
            path.display(),
            find_table_line(text, "fluid").unwrap_or(1),
            need.0,
            need.1,
            need.2
        )));
    }
    Ok(())
}

/// Checks a plate case before it is built: the core's `Config::validate`,
/// the capacity, and the harness's own ranges.
pub fn check_plate_case(
    path: &Path,
    text: &str,
    case: &PlateCase,
    angle_from_cli: bool,
) -> Result<(), HarnessError> {
    let note = angle_from_cli.then_some(("angle_deg", "angle (command line)"));
    case.config
        .validate()
        .map_err(|e| core_error(path, text, "plate", &e, note))?;
    if !(case.angle_deg.is_finite() && (0.0..=MAX_ANGLE_DEG).contains(&case.angle_deg)) {
        let e = mps_core::Error::InvalidParameter {
            name: "angle_deg",
            reason: "must be in [0, 45] degrees",
        };
        return Err(core_error(path, text, "plate", &e, note));
    }
    for (k, g) in case.gauges.iter().enumerate() {
        if !g.is_finite() {
            return Err(key_error(
                path,
                text,
                "plate",
                "gauges_m",
                &format!("gauge {k} is not finite"),
            ));
        }
    }
    let need = needed_particles(
        &case.tank,
        case.fluid_nx,
        case.fluid_ny,
        case.plate_nx,
        case.plate_ny,
    );
    capacity_check(
        path,
        text,
        "plate",
        need,
        mps_core::PLATE_PARTICLES,
        "PlateSolver",
    )
}

fn check_plate(spec: &PlateSpec) -> Result<(), HarnessError> {
    check_plate_case(&spec.path, &spec.text, &spec.case, false)?;
    for (k, a) in spec.file.sweep.angles_deg.iter().enumerate() {
        if !(a.is_finite() && (0.0..=MAX_ANGLE_DEG).contains(a)) {
            return Err(key_error(
                &spec.path,
                &spec.text,
                "sweep",
                "angles_deg",
                &format!("angle {k} ({a} deg) is outside 0 to 45 degrees"),
            ));
        }
    }
    if spec.file.sweep.angles_deg.is_empty() {
        return Err(key_error(
            &spec.path,
            &spec.text,
            "sweep",
            "angles_deg",
            "must list at least one angle",
        ));
    }
    Ok(())
}

/// Checks a block case before it is built.
pub fn check_block(
    spec: &BlockSpec,
    case: &BlockCase,
    density_from_cli: bool,
) -> Result<(), HarnessError> {
    let note = density_from_cli.then_some(("density", "density (command line)"));
    case.config
        .validate()
        .map_err(|e| core_error(&spec.path, &spec.text, "block", &e, note))?;
    if !(case.density.is_finite() && case.density > 0.0) {
        let e = mps_core::Error::InvalidParameter {
            name: "density",
            reason: "must be > 0 kg/m^3",
        };
        return Err(core_error(&spec.path, &spec.text, "block", &e, note));
    }
    let need = needed_particles(
        &case.tank,
        case.fluid_nx,
        case.fluid_ny,
        case.block_nx,
        case.block_ny,
    );
    capacity_check(
        &spec.path,
        &spec.text,
        "block",
        need,
        mps_core::BLOCK_PARTICLES,
        "BlockSolver",
    )
}

/// Loads a file that must be of `kind`.
pub fn load_kind(path: &Path, kind: &str) -> Result<CaseSpec, HarnessError> {
    let spec = load(path)?;
    let got = spec.kind();
    if got != kind {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        return Err(key_error(
            path,
            &text,
            "case",
            "kind",
            &format!("is `{got}`, expected `{kind}`"),
        ));
    }
    Ok(spec)
}

/// Loads a case file that must be a plate case.
pub fn plate_file(path: &Path) -> Result<PlateSpec, HarnessError> {
    match load_kind(path, "plate")? {
        CaseSpec::Plate(s) => Ok(s),
        _ => Err(HarnessError::input(format!(
            "{}: case.kind: expected `plate`",
            path.display()
        ))),
    }
}

/// Loads a case file that must be a block case.
pub fn block_file(path: &Path) -> Result<BlockSpec, HarnessError> {
    match load_kind(path, "block")? {
        CaseSpec::Block(s) => Ok(s),
        _ => Err(HarnessError::input(format!(
            "{}: case.kind: expected `block`",
            path.display()
        ))),
    }
}
