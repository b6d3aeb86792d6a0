//! The case file's schema: one struct per TOML table, every key required
//! and unknown keys rejected (`deny_unknown_fields`), and the translation
//! of a file into the core's cases ([`PlateCase`], [`BlockCase`],
//! [`DamBreakCase`], [`HydrostaticCase`]).

use mps_core::cases::{
    BlockCase, DamBreakCase, HydrostaticCase, Packing, PlateCase, Tank, WedgeCase,
};
use mps_core::config::{
    Collision, GradientForm, Kernel, LinearSolver, PpeOperator, Pressure, Source, Surface,
    SurfaceTest, TimeStep,
};
use mps_core::{Config, LinearSolverKind};
use serde::Deserialize;
use std::path::PathBuf;

mod block;
mod names;
mod plate;
mod still_and_dam;
mod wedge;

pub use block::*;
pub use names::*;
pub use plate::*;
pub use still_and_dam::*;
pub use wedge::*;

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

/// `[fluid]` of a block or plate file: the water's size and its start lattice.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LatticeFluidFile {
    /// Fluid columns (the water's width in `l0`).
    pub nx: u32,
    /// Fluid rows (the water's depth in `l0`).
    pub ny: u32,
    /// Start lattice of the water and the tank.
    pub lattice: LatticeName,
}

impl LatticeFluidFile {
    /// The core's start lattice.
    pub fn packing(&self) -> Packing {
        match self.lattice {
            LatticeName::Square => Packing::Square,
            LatticeName::Triangular => Packing::Triangular,
        }
    }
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

impl Numerics {
    /// The core configuration (its `domain` is left at the default: the
    /// builders set it from the tank).
    pub fn config(&self, p: &Physics) -> Config {
        let relaxation = self.relaxation;
        Config {
            kernel: Kernel {
                l0: self.l0_m,
                re_small: self.re_small_l0,
                re_lap: self.re_lap_l0,
            },
            time: TimeStep {
                courant: self.courant,
                dt_max: self.dt_max_s,
                body_courant: self.body_courant,
                contact_courant: self.contact_courant,
            },
            physics: mps_core::config::Physics {
                rho: p.water_density_kg_m3,
                gx: p.gravity_x_m_s2,
                gy: p.gravity_y_m_s2,
                nu: p.viscosity_m2_s,
            },
            surface: Surface {
                test: match self.surface_test {
                    SurfaceName::NumberDensity => SurfaceTest::NumberDensity,
                    SurfaceName::Distribution => SurfaceTest::Distribution {
                        threshold: self.surface_threshold_l0,
                    },
                    SurfaceName::Enclosure => SurfaceTest::Enclosure,
                },
                beta: self.beta,
                wall_surface: self.wall_surface,
            },
            pressure: Pressure {
                gradient: match self.gradient {
                    GradientName::Stabilised => GradientForm::Stabilised,
                    GradientName::Printed => GradientForm::Printed,
                    GradientName::Pairwise => GradientForm::Pairwise,
                },
                source: match self.ppe_source {
                    SourceName::Density => Source::Density { relaxation },
                    SourceName::Mixed => Source::Mixed { relaxation },
                    SourceName::Divergence => Source::Divergence {
                        relaxation,
                        density_time: self.density_time_s,
                    },
                },
                operator: match self.ppe_operator {
                    OperatorName::Laplacian => PpeOperator::Laplacian,
                    OperatorName::Projection => PpeOperator::Projection {
                        blend: self.projection_blend,
                    },
                },
                compressibility: self.compressibility_per_pa,
                clamp_negative: self.clamp_negative_pressure,
            },
            linear_solver: LinearSolver {
                kind: match self.linear_solver {
                    SolverName::Pcg => LinearSolverKind::Pcg,
                    SolverName::Jacobi => LinearSolverKind::Jacobi,
                    SolverName::PcgSgs => LinearSolverKind::PcgSgs,
                    SolverName::PcgCoarse => LinearSolverKind::PcgCoarse,
                },
                tolerance: self.tolerance,
                max_iterations: self.max_iterations,
                require_convergence: self.require_convergence,
            },
            collision: if self.collision {
                Some(Collision {
                    distance: self.collision_distance_l0,
                    restitution: self.collision_restitution,
                })
            } else {
                None
            },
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
