//! The block file (`kind = "block"`): its tables and the core's `BlockCase` from them.

use super::*;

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

/// A whole block file.
#[derive(Deserialize, Debug, Clone, PartialEq)]
// Top-level tables are checked by the loader (the solver\'s are `Config`\'s).
pub struct BlockFile {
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
    /// `[block]`.
    pub block: BlockBody,
    /// `[analysis]`.
    pub analysis: BlockAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

/// Thresholds of the block analysis (in `l0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockAnalysis {
    /// See [`BlockAnalysisFile::floor_clearance_l0`].
    pub floor_clearance_l0: f32,
    /// See [`BlockAnalysisFile::bottom_contact_l0`].
    pub bottom_contact_l0: f32,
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

impl BlockFile {
    /// The core's case at `density` (kg/m^3).
    pub fn case_at(&self, density: f32) -> BlockCase {
        BlockCase {
            config: self.config,
            tank: self.tank.tank(),
            fluid_nx: self.fluid.nx,
            fluid_ny: self.fluid.ny,
            block_nx: self.block.nx,
            block_ny: self.block.ny,
            density,
            gap: self.block.gap_m,
            headroom: self.block.headroom_m,
            packing: self.fluid.packing(),
        }
    }
}
