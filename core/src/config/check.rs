//! The checks' vocabulary and [`Config::validate`], which runs each group's
//! check (beside the group's fields) and those that span groups.

use super::*;
use crate::error::{require, ConfigKey, Error, Param};

/// The parameters of one case-file table: `key("time")("courant")`.
pub(crate) fn key(table: &'static str) -> impl Fn(&'static str) -> Param {
    move |key| Param::Config(ConfigKey { table, key })
}

/// A finite value `> 0`.
pub(super) fn positive(v: f32, name: Param) -> Result<(), Error> {
    require(v.is_finite(), name, "must be finite")?;
    require(v > 0.0, name, "must be > 0")
}

impl Config {
    /// Checks every field, group by group; the error names the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        self.kernel.check()?;
        self.time.check()?;
        self.physics.check()?;
        self.surface.check()?;
        self.pressure.check()?;
        self.linear_solver.check()?;
        if let Some(c) = self.collision {
            c.check()?;
        }
        if let Some(sh) = self.shifting {
            sh.check()?;
        }
        // Across groups: the projection has no Gauss-Seidel sweep.
        require(
            !(matches!(self.pressure.operator, PpeOperator::Projection { .. })
                && self.linear_solver.kind == LinearSolverKind::PcgSgs),
            key("linear_solver")("kind"),
            "the projection operator has no Gauss-Seidel sweep: use pcg or jacobi",
        )?;
        self.domain.check()
    }
}
