//! The validation files of still water (`kind = "hydrostatic"`) and the dam break (`kind = "dambreak"`).

use super::*;
use std::path::Path;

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
// Top-level tables are checked by the loader (the solver\'s are `Config`\'s).
pub struct DamBreakFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// The solver's tables (`[kernel]`, `[time]`, `[physics]`, `[surface]`,
    /// `[pressure]`, `[linear_solver]`, `[collision]`, `[shifting]`): read
    /// into the core's [`Config`] by [`crate::casefile::load`].
    #[serde(skip)]
    pub config: Config,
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
// Top-level tables are checked by the loader (the solver\'s are `Config`\'s).
pub struct HydrostaticFile {
    /// `[case]`.
    pub case: CaseMeta,
    /// The solver's tables (`[kernel]`, `[time]`, `[physics]`, `[surface]`,
    /// `[pressure]`, `[linear_solver]`, `[collision]`, `[shifting]`): read
    /// into the core's [`Config`] by [`crate::casefile::load`].
    #[serde(skip)]
    pub config: Config,
    /// `[water]`.
    pub water: WaterFile,
    /// `[tank]`.
    pub tank: LayersFile,
    /// `[analysis]`.
    pub analysis: HydrostaticAnalysisFile,
    /// `[output]`.
    pub output: OutputFile,
}

/// A loaded validation case file (the dam break, still water): the file it
/// came from and its text, the parsed file `F`, the core's case `C`, and
/// the run's end time and output interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded<F, C> {
    /// The file it came from.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The parsed file.
    pub file: F,
    /// The core's case.
    pub case: C,
    /// End time and output interval.
    pub settings: RunSettings,
}

impl<F, C> Loaded<F, C> {
    /// Its parts.
    pub fn new(path: &Path, text: String, file: F, case: C, settings: RunSettings) -> Self {
        let path = path.to_path_buf();
        Loaded {
            path,
            text,
            file,
            case,
            settings,
        }
    }
}

/// A loaded dam-break file.
pub type DamBreakSpec = Loaded<DamBreakFile, DamBreakCase>;
/// A loaded still-water file.
pub type HydrostaticSpec = Loaded<HydrostaticFile, HydrostaticCase>;

impl DamBreakFile {
    /// The core's case.
    pub fn case(&self) -> DamBreakCase {
        DamBreakCase {
            config: self.config,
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
            config: self.config,
            width: self.water.width,
            depth: self.water.depth,
            wall_layers: self.tank.wall_layers,
            dummy_layers: self.tank.dummy_layers,
        }
    }
}
