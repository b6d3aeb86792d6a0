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
        match casefile::load(f) {
            Ok(CaseSpec::Plate(s)) => say!(
                "  {:<8} plate  {} (run: harness plate <angle>, harness sweep plate; end time {} s)",
                stem(f),
                s.file.case.description,
                s.settings.end_time
            ),
            Ok(CaseSpec::Block(s)) => say!(
                "  {:<8} block  {} (run: harness block <density|all>; densities {:?} kg/m^3; end time {} s)",
                stem(f),
                s.file.case.description,
                s.file.block.densities_kg_m3,
                s.settings.end_time
            ),
            Ok(CaseSpec::DamBreak(s)) => say!(
                "  {:<8} dambreak  {} (run: harness dambreak; end time {} s)",
                stem(f),
                s.file.case.description,
                s.settings.end_time
            ),
            Ok(CaseSpec::Hydrostatic(s)) => say!(
                "  {:<8} hydrostatic  {} (run: harness hydrostatic; end time {} s)",
                stem(f),
                s.file.case.description,
                s.settings.end_time
            ),
            Ok(CaseSpec::Wedge(s)) => say!(
                "  {:<8} wedge  {} (run: harness wedge <deadrise>; file's {} deg, end time {:.5} s)",
                stem(f),
                s.file.case.description,
                s.file.wedge.deadrise_deg,
                s.settings.end_time
            ),
            Err(e) => say!("  {:<8} (invalid: {e})", stem(f)),
        }
    }
    let r = cases.join("reference");
    if r.is_dir() {
        say!("reference table: {}", shown(&r));
    }
    Ok(())
}
