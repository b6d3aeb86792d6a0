//! Case files (`cases/*.toml`): their schema, parsing with file/line/key
//! error messages, and their translation into the core's
//! [`mps_core::cases::BlockCase`] and [`mps_core::cases::PlateCase`].
//!
//! The case's own tables (`[case]`, `[tank]`, `[plate]`, ...) must give
//! every key; the solver's tables (`[kernel]`, `[time]`, `[physics]`,
//! `[surface]`, `[pressure]`, `[linear_solver]`, `[collision]`,
//! `[shifting]`) are read straight into the core's [`Config`] (its `serde`
//! feature), where a key left out takes the core's default. Unknown tables
//! and keys are rejected everywhere, so that a typo cannot go unseen.
//! Keys carry their unit as a suffix (`_m`, `_s`, `_kg_m3`, `_l0` for
//! multiples of the particle spacing, ...); dimensionless keys have none.

mod checks;
mod fields;
mod messages;
mod schema;
mod spans;

pub use checks::*;
pub use messages::{core_error, key_error};
pub use schema::*;

use crate::error::HarnessError;
use checks::{check_layers, check_plate, check_validation_case, settings};
use messages::{toml_error, Source};
use mps_core::Config;
use std::path::Path;

/// Parses `text` as a case file `F`: `F`'s own tables (their keys checked
/// by `F`'s schema), the solver's tables into the core's [`Config`] (put in
/// the file by `put`; a key left out takes the core's default), and no
/// other table or top-level key.
fn parse<F: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
    put: impl FnOnce(&mut F, Config),
) -> Result<F, HarnessError> {
    let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(path, text, &e, true))?;
    let (own, solver) = (fields::fields_of::<F>(), solver_tables());
    if let Some(k) = table
        .keys()
        .find(|k| !own.contains(&k.as_str()) && !solver.contains(&k.as_str()))
    {
        let line = spans::Spans::of(text).table_line(k).unwrap_or(1);
        let known: Vec<String> = own.iter().chain(solver).map(|t| format!("[{t}]")).collect();
        return Err(HarnessError::input(format!(
            "{}:{line}: {k}: unknown table, expected one of {}",
            path.display(),
            known.join(", ")
        )));
    }
    let mut file: F = toml::from_str(text).map_err(|e| toml_error(path, text, &e, false))?;
    let config: Config = toml::from_str(text).map_err(|e| toml_error(path, text, &e, false))?;
    put(&mut file, config);
    Ok(file)
}

fn load_plate(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: PlateFile = parse(path, &text, |f: &mut PlateFile, c| f.config = c)?;
    let settings = settings(path, &text, &file.output)?;
    let case = file.case_at(file.plate.angle_deg);
    let spec = PlateSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
    };
    check_plate(&spec)?;
    Ok(CaseSpec::Plate(spec))
}

fn load_block(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: BlockFile = parse(path, &text, |f: &mut BlockFile, c| f.config = c)?;
    let settings = settings(path, &text, &file.output)?;
    let source = Source::new(path, &text);
    let densities = &file.block.densities_kg_m3;
    let why = "must list at least one density";
    let block = source.table("block");
    block.require(!densities.is_empty(), "densities_kg_m3", why)?;
    let analysis = BlockAnalysis {
        floor_clearance_l0: file.analysis.floor_clearance_l0,
        bottom_contact_l0: file.analysis.bottom_contact_l0,
    };
    let table = source.table("analysis");
    table.non_negative(analysis.floor_clearance_l0.into(), "floor_clearance_l0")?;
    table.non_negative(analysis.bottom_contact_l0.into(), "bottom_contact_l0")?;
    let case = file.case_at(densities[0]);
    let spec = BlockSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
        analysis,
    };
    for &d in &spec.file.block.densities_kg_m3 {
        check_block(&spec, &spec.file.case_at(d), false)?;
    }
    Ok(CaseSpec::Block(spec))
}

fn load_wedge(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: WedgeFile = parse(path, &text, |f: &mut WedgeFile, c| f.config = c)?;
    let source = Source::new(path, &text);
    let (a, analysis) = (&file.analysis, source.table("analysis"));
    let (instants, end) = (&a.instants_wetted_fraction, a.end_wetted_fraction);
    let in_01 = |f: &f64| f.is_finite() && *f > 0.0 && *f < 1.0;
    let ok = !instants.is_empty() && instants.iter().all(in_01);
    let why = "must list fractions in (0, 1)";
    analysis.require(ok, "instants_wetted_fraction", why)?;
    let ok = end.is_finite() && end > 0.0 && end <= 1.0;
    analysis.require(ok, "end_wetted_fraction", "must be in (0, 1]")?;
    let why = "every instant must come before the end (end_wetted_fraction)";
    let ok = !instants.iter().any(|f| *f > end);
    analysis.require(ok, "instants_wetted_fraction", why)?;
    let ok = a.average_fraction.is_finite() && (0.0..0.5).contains(&a.average_fraction);
    analysis.require(ok, "average_fraction", "must be in [0, 0.5)")?;
    analysis.positive(a.bin_l0, "bin_l0")?;
    let output = source.table("output");
    output.positive(file.output.output_interval_s, "output_interval_s")?;
    let case = file.case_at(file.wedge.deadrise_deg);
    let spec = WedgeSpec {
        path: path.to_path_buf(),
        settings: file.settings(&case),
        text,
        file,
        case,
    };
    check_wedge_case(&spec, &spec.case, false)?;
    Ok(CaseSpec::Wedge(spec))
}

fn load_dam_break(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: DamBreakFile = parse(path, &text, |f: &mut DamBreakFile, c| f.config = c)?;
    let settings = settings(path, &text, &file.output)?;
    let source = Source::new(path, &text);
    let (c, column) = (&file.column, source.table("column"));
    column.require(c.width >= 2, "width", "must be >= 2")?;
    column.require(c.tank_widths >= 2, "tank_widths", "must be >= 2")?;
    check_layers(&source, &file.tank)?;
    let (a, analysis) = (&file.analysis, source.table("analysis"));
    analysis.non_negative(a.front_band_l0.into(), "front_band_l0")?;
    analysis.non_negative(a.front_offset_l0.into(), "front_offset_l0")?;
    analysis.require(a.front_band_l0 > 0.0, "front_band_l0", "must be > 0")?;
    analysis.positive(a.compare_t_max, "compare_t_max")?;
    // The front is compared in Martin & Moyce's variables, T = t sqrt(2g/a)
    // and Z = z/a: they need the column to fall down, along -y.
    source.table("physics").require(
        file.config.physics.gy < 0.0,
        "gravity_y_m_s2",
        "must be < 0 for the dam break (its front is compared in T = t sqrt(2g/a), with gravity along -y)",
    )?;
    let case = file.case();
    check_validation_case(path, &text, &case.config, case.need().total(), "column")?;
    Ok(CaseSpec::DamBreak(Loaded::new(
        path, text, file, case, settings,
    )))
}

fn load_hydrostatic(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: HydrostaticFile = parse(path, &text, |f: &mut HydrostaticFile, c| f.config = c)?;
    let settings = settings(path, &text, &file.output)?;
    let source = Source::new(path, &text);
    let water = source.table("water");
    water.require(file.water.width >= 1, "width", "must be >= 1")?;
    water.require(file.water.depth >= 2, "depth", "must be >= 2")?;
    check_layers(&source, &file.tank)?;
    let (from, analysis) = (file.analysis.average_from_s, source.table("analysis"));
    analysis.non_negative(from, "average_from_s")?;
    let why = "must be before output.end_time_s";
    analysis.require(from < settings.end_time, "average_from_s", why)?;
    let case = file.case();
    check_validation_case(path, &text, &case.config, case.need().total(), "water")?;
    Ok(CaseSpec::Hydrostatic(Loaded::new(
        path, text, file, case, settings,
    )))
}

/// The tables of a case file read into the core's [`Config`] (its groups,
/// read from its `Deserialize` derive), in the order of its fields.
pub fn solver_tables() -> &'static [&'static str] {
    fields::fields_of::<Config>()
}

/// Reads and parses a case file of either kind.
pub fn load(path: &Path) -> Result<CaseSpec, HarnessError> {
    let bytes = crate::output::read_regular(path, crate::output::CASE_FILE_LIMIT).map_err(|e| {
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
                    "must be a string (\"block\", \"plate\", \"wedge\", \"dambreak\" or \"hydrostatic\")",
                ))
            }
            None => return Err(key_error(
                path,
                &text,
                "case",
                "kind",
                "missing: the case kind (\"block\", \"plate\", \"wedge\", \"dambreak\" or \"hydrostatic\")",
            )),
        };
    match kind.as_str() {
        "plate" => load_plate(path, text),
        "block" => load_block(path, text),
        "dambreak" => load_dam_break(path, text),
        "hydrostatic" => load_hydrostatic(path, text),
        "wedge" => load_wedge(path, text),
        other => Err(key_error(
            path,
            &text,
            "case",
            "kind",
            &format!("unknown case `{other}` (expected \"block\", \"plate\", \"wedge\", \"dambreak\" or \"hydrostatic\")"),
        )),
    }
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

/// A loader of one kind of case file: [`load_kind`], then its spec.
macro_rules! loader {
    ($($(#[$doc:meta])* $name:ident: $kind:literal => $variant:ident($spec:ty);)*) => {$(
        $(#[$doc])*
        pub fn $name(path: &Path) -> Result<$spec, HarnessError> {
            match load_kind(path, $kind)? {
                CaseSpec::$variant(s) => Ok(s),
                _ => Err(HarnessError::input(format!(
                    "{}: case.kind: expected `{}`",
                    path.display(),
                    $kind
                ))),
            }
        }
    )*};
}

loader! {
    /// Loads a case file that must be a plate case.
    plate_file: "plate" => Plate(PlateSpec);
    /// Loads a case file that must be a wedge case.
    wedge_file: "wedge" => Wedge(WedgeSpec);
    /// Loads a case file that must be a block case.
    block_file: "block" => Block(BlockSpec);
    /// Loads a still-water case file.
    hydrostatic_file: "hydrostatic" => Hydrostatic(HydrostaticSpec);
    /// Loads a dam-break case file.
    dam_break_file: "dambreak" => DamBreak(DamBreakSpec);
}
