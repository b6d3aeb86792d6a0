//! The case file's schema: one struct per TOML table of the case (its
//! keys required, unknown keys rejected: `deny_unknown_fields`), the
//! solver's tables read into the core's own [`Config`] (its keys may be
//! left out: they take the core's defaults), and the translation of a file
//! into the core's cases ([`PlateCase`], [`BlockCase`],
//! [`DamBreakCase`], [`HydrostaticCase`]).

use mps_core::cases::{
    BlockCase, DamBreakCase, HydrostaticCase, Packing, PlateCase, Tank, WedgeCase,
};
use mps_core::Config;
use serde::Deserialize;
use std::path::PathBuf;

mod block;
mod plate;
mod still_and_dam;
mod wedge;

pub use block::*;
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
    pub lattice: Packing,
}

impl LatticeFluidFile {
    /// The core's start lattice.
    pub fn packing(&self) -> Packing {
        self.lattice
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
