//! `harness list`: the case files of the cases folder, one line each.

use super::stem;
use crate::casefile::{self, CaseSpec};
use crate::error::HarnessError;
use crate::run::job::shown;
use std::path::{Path, PathBuf};

/// `harness list`: the case files, sorted by name.
pub(super) fn list(cases: &Path) -> Result<(), HarnessError> {
    let rd = std::fs::read_dir(cases).map_err(|e| {
        HarnessError::input(format!(
            "{}: cannot read the cases directory: {e}",
            cases.display()
        ))
    })?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().map(|x| x == "toml").unwrap_or(false))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(HarnessError::input(format!(
            "{}: no case files (*.toml) in the cases directory",
            cases.display()
        )));
    }
    say!("cases in {}:", shown(cases));
    for f in &files {
        let spec = match casefile::load(f) {
            Ok(spec) => spec,
            Err(e) => {
                say!("  {:<8} (invalid: {e})", stem(f));
                continue;
            }
        };
        let (description, run) = match &spec {
            CaseSpec::Plate(s) => (
                &s.file.case.description,
                format!(
                    "harness plate <angle>, harness sweep plate; end time {} s",
                    s.settings.end_time
                ),
            ),
            CaseSpec::Block(s) => (
                &s.file.case.description,
                format!(
                    "harness block <density|all>; densities {:?} kg/m^3; end time {} s",
                    s.file.block.densities_kg_m3, s.settings.end_time
                ),
            ),
            CaseSpec::DamBreak(s) => (
                &s.file.case.description,
                format!("harness dambreak; end time {} s", s.settings.end_time),
            ),
            CaseSpec::Hydrostatic(s) => (
                &s.file.case.description,
                format!("harness hydrostatic; end time {} s", s.settings.end_time),
            ),
            CaseSpec::Wedge(s) => (
                &s.file.case.description,
                format!(
                    "harness wedge <deadrise>; file's {} deg, end time {:.5} s",
                    s.file.wedge.deadrise_deg, s.settings.end_time
                ),
            ),
        };
        let kind = spec.kind();
        say!("  {:<8} {kind}  {description} (run: {run})", stem(f));
    }
    let r = cases.join("reference");
    if r.is_dir() {
        say!("reference table: {}", shown(&r));
    }
    Ok(())
}
