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
use checks::{check_plate, check_validation_case, settings};
use messages::toml_error;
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
    let (own, solver) = (fields::fields_of::<F>(), fields::fields_of::<Config>());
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

fn load_dam_break(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: DamBreakFile = parse(path, &text, |f: &mut DamBreakFile, c| f.config = c)?;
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
    if !(file.config.physics.gy < 0.0) {
        return Err(key_error(
            path,
            &text,
            "physics",
            "gravity_y_m_s2",
            "must be < 0 for the dam break (its front is compared in T = t sqrt(2g/a), with gravity along -y)",
        ));
    }
    let case = file.case();
    check_validation_case(path, &text, &case.config, case.need().total(), "column")?;
    Ok(CaseSpec::DamBreak(DamBreakSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
    }))
}

fn load_hydrostatic(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: HydrostaticFile = parse(path, &text, |f: &mut HydrostaticFile, c| f.config = c)?;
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
    check_validation_case(path, &text, &case.config, case.need().total(), "water")?;
    Ok(CaseSpec::Hydrostatic(HydrostaticSpec {
        path: path.to_path_buf(),
        text,
        file,
        case,
        settings,
    }))
}

fn load_wedge(path: &Path, text: String) -> Result<CaseSpec, HarnessError> {
    let file: WedgeFile = parse(path, &text, |f: &mut WedgeFile, c| f.config = c)?;
    let a = &file.analysis;
    if a.instants_wetted_fraction.is_empty()
        || !a
            .instants_wetted_fraction
            .iter()
            .all(|f| f.is_finite() && *f > 0.0 && *f < 1.0)
    {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "instants_wetted_fraction",
            "must list fractions in (0, 1)",
        ));
    }
    if !(a.end_wetted_fraction.is_finite()
        && a.end_wetted_fraction > 0.0
        && a.end_wetted_fraction <= 1.0)
    {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "end_wetted_fraction",
            "must be in (0, 1]",
        ));
    }
    if a.instants_wetted_fraction
        .iter()
        .any(|f| *f > a.end_wetted_fraction)
    {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "instants_wetted_fraction",
            "every instant must come before the end (end_wetted_fraction)",
        ));
    }
    if !(a.average_fraction.is_finite() && (0.0..0.5).contains(&a.average_fraction)) {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "average_fraction",
            "must be in [0, 0.5)",
        ));
    }
    if !(a.bin_l0.is_finite() && a.bin_l0 > 0.0) {
        return Err(key_error(
            path,
            &text,
            "analysis",
            "bin_l0",
            "must be finite and > 0",
        ));
    }
    if !(file.output.output_interval_s.is_finite() && file.output.output_interval_s > 0.0) {
        return Err(key_error(
            path,
            &text,
            "output",
            "output_interval_s",
            "must be finite and > 0",
        ));
    }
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
        "plate" => {
            let file: PlateFile = parse(path, &text, |f: &mut PlateFile, c| f.config = c)?;
            let settings = settings(path, &text, &file.output)?;
            let case = file.case_at(file.plate.angle_deg);
            let spec = PlateSpec { path: path.to_path_buf(), text, file, case, settings };
            check_plate(&spec)?;
            Ok(CaseSpec::Plate(spec))
        }
        "block" => {
            let file: BlockFile = parse(path, &text, |f: &mut BlockFile, c| f.config = c)?;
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
