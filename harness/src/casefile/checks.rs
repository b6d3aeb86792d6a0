//! Checks of a parsed case beyond its schema: ranges the core's
//! validation does not know (the angle, the densities, the output times)
//! and the particle capacity, each error pointing at the file's key.

use super::messages::{core_error, key_error, Source};
use super::schema::*;
use super::spans::Spans;
use crate::error::HarnessError;
use mps_core::cases::{BlockCase, Need, PlateCase, WedgeCase};
use mps_core::{Config, Param};
use std::path::Path;

pub(super) fn check_validation_case(
    path: &Path,
    text: &str,
    cfg: &Config,
    need: u64,
    table: &'static str,
) -> Result<(), HarnessError> {
    cfg.validate()
        .map_err(|e| core_error(path, text, table, &e, None))?;
    let cap = crate::sizes::LARGEST;
    if need > cap as u64 {
        return Err(HarnessError::input(format!(
            "{}:{}: [{table}]/[tank]: {need} particles exceed the largest compiled capacity {cap} (harness::sizes)",
            path.display(),
            Spans::of(text).table_line(table).unwrap_or(1)
        )));
    }
    Ok(())
}

/// `[tank]` of a validation file: at least one wall layer.
pub(super) fn check_layers(source: &Source, t: &LayersFile) -> Result<(), HarnessError> {
    let tank = source.table("tank");
    tank.require(t.wall_layers >= 1, "wall_layers", "must be >= 1")
}

pub(super) fn settings(
    path: &Path,
    text: &str,
    o: &OutputFile,
) -> Result<RunSettings, HarnessError> {
    let output = Source::new(path, text).table("output");
    output.positive(o.end_time_s, "end_time_s")?;
    output.positive(o.output_interval_s, "output_interval_s")?;
    Ok(RunSettings {
        end_time: o.end_time_s,
        output_interval: o.output_interval_s,
        allow_unhealthy: o.allow_unhealthy,
    })
}

/// `need` against `capacity` (named `alias`); `body` names the body's
/// particles in the message (`plate.nx*plate.ny`).
fn capacity_check(
    path: &Path,
    text: &str,
    body: &str,
    need: Need,
    capacity: usize,
    alias: &str,
) -> Result<(), HarnessError> {
    let total = need.total();
    if total > capacity as u64 {
        return Err(HarnessError::input(format!(
            "{}:{}: fluid.nx*fluid.ny + [tank] + {body}: {total} particles ({} fluid + {} wall/dummy + {} body) exceed the compiled capacity {capacity} of {alias}",
            path.display(),
            Spans::of(text).table_line("fluid").unwrap_or(1),
            need.fluid,
            need.tank,
            need.body
        )));
    }
    Ok(())
}

/// The slowest transducer a plate case may have (s).
pub const MAX_SENSOR_TAU: f32 = 0.1;

/// The triangular lattice's layout rules (`mps_core::cases::TriangularPool`),
/// each reported at its key before the capacity is checked: the water
/// fills the tank, the tank has no dummy layers, the side walls are at
/// least as high as the water.
fn check_pool(
    path: &Path,
    text: &str,
    pool: Option<mps_core::cases::TriangularPool>,
    fluid_nx: u32,
    tank: &mps_core::cases::Tank,
) -> Result<(), HarnessError> {
    let Some(p) = pool else { return Ok(()) };
    if fluid_nx != tank.inner_width {
        return Err(key_error(path, text, "fluid", "nx", &format!(
            "must equal tank.inner_width_l0 ({}) on the triangular lattice (fluid.lattice): the water fills the tank",
            tank.inner_width
        )));
    }
    if tank.dummy_layers != 0 {
        return Err(key_error(
            path,
            text,
            "tank",
            "dummy_layers",
            "must be 0 on the triangular lattice (fluid.lattice): its walls are PPE unknowns",
        ));
    }
    if p.columns < 2 {
        return Err(key_error(
            path,
            text,
            "fluid",
            "nx",
            &format!(
                "gives {} columns of the triangular lattice: at least 2 are needed",
                p.columns
            ),
        ));
    }
    if p.rows == 0 {
        return Err(key_error(
            path,
            text,
            "fluid",
            "ny",
            "gives no row of the triangular lattice: at least 1 is needed",
        ));
    }
    if p.side_rows < p.rows {
        return Err(key_error(path, text, "tank", "side_height_l0", &format!(
            "gives side walls of {} rows of the triangular lattice, lower than the water's {} rows (fluid.ny): the walls must be at least as high as the water",
            p.side_rows, p.rows
        )));
    }
    Ok(())
}

/// A body case's `config` through the core's `Config::validate`, then the
/// body's own parameter `(param, cli, ok, reason)`: `ok`, or the core's
/// error for `param` of `reason`; `cli` is the parameter's name on the
/// command line when its value came from there (the messages then name it
/// instead of the file's key). Errors are located in the body's table of
/// the file at `(path, text, table)`.
fn check_body_config(
    (path, text, table): (&Path, &str, &'static str),
    config: &Config,
    (param, cli, ok, reason): (Param, Option<&str>, bool, &'static str),
) -> Result<(), HarnessError> {
    let note = cli.map(|name| (param, name));
    config
        .validate()
        .map_err(|e| core_error(path, text, table, &e, note))?;
    if !ok {
        let e = mps_core::Error::InvalidParameter {
            name: param,
            reason,
        };
        return Err(core_error(path, text, table, &e, note));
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
    let cli = angle_from_cli.then_some("angle (command line)");
    let ok = case.angle_deg.is_finite() && (0.0..=MAX_ANGLE_DEG).contains(&case.angle_deg);
    let angle = (Param::AngleDeg, cli, ok, "must be in [0, 45] degrees");
    check_body_config((path, text, "plate"), &case.config, angle)?;
    // A transducer slower than this reads nothing of an impact, whose
    // peaks last milliseconds: its Cp would be near zero without a word.
    if !(case.sensor_tau <= MAX_SENSOR_TAU) {
        return Err(key_error(
            path,
            text,
            "plate",
            "sensor_time_constant_s",
            &format!("must be at most {MAX_SENSOR_TAU} s: a slower transducer reads nothing of an impact (its peaks last milliseconds)"),
        ));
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
    check_pool(path, text, case.pool(), case.fluid_nx, &case.tank)?;
    let need = case.need();
    capacity_check(
        path,
        text,
        "plate.nx*plate.ny",
        need,
        mps_core::PLATE_PARTICLES,
        "mps_core::PlateSolver",
    )
}

pub(super) fn check_plate(spec: &PlateSpec) -> Result<(), HarnessError> {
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
    let cli = density_from_cli.then_some("density (command line)");
    let ok = case.density.is_finite() && case.density > 0.0;
    let density = (Param::Density, cli, ok, "must be > 0 kg/m^3");
    check_body_config((&spec.path, &spec.text, "block"), &case.config, density)?;
    check_pool(
        &spec.path,
        &spec.text,
        case.pool(),
        case.fluid_nx,
        &case.tank,
    )?;
    let need = case.need();
    capacity_check(
        &spec.path,
        &spec.text,
        "block.nx*block.ny",
        need,
        mps_core::BLOCK_PARTICLES,
        "mps_core::BlockSolver",
    )
}

/// Checks a wedge case before it is built: the core's `Config::validate`,
/// the deadrise (in (0, 90) degrees; `deadrise_from_cli` names the command
/// line instead of the file), the body's size and the capacity. The
/// builder's own checks (a wedge wider than the tank) come when the case is
/// built, before any output is written.
pub fn check_wedge_case(
    spec: &WedgeSpec,
    case: &WedgeCase,
    deadrise_from_cli: bool,
) -> Result<(), HarnessError> {
    let (path, text) = (&spec.path, &spec.text);
    let cli = deadrise_from_cli.then_some("deadrise (command line)");
    let d = case.deadrise_deg;
    let ok = d.is_finite() && d > 0.0 && d < 90.0;
    let deadrise = (Param::Deadrise, cli, ok, "must be in (0, 90) degrees");
    check_body_config((path, text, "wedge"), &case.config, deadrise)?;
    let w = &spec.file.wedge;
    if !(w.half_width_m.is_finite() && w.half_width_m > 0.0) || case.face_particles == 0 {
        return Err(key_error(
            path,
            text,
            "wedge",
            "half_width_m",
            "must be finite and at least one particle spacing",
        ));
    }
    if w.layers == 0 {
        return Err(key_error(path, text, "wedge", "layers", "must be >= 1"));
    }
    capacity_check(
        path,
        text,
        "the wedge's two faces",
        case.need(),
        crate::sizes::LARGEST,
        "harness::sizes::Solver64k, the largest",
    )
}
