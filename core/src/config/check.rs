//! The checks of a [`Config`] and the case-file key of each parameter.

use super::*;
use crate::error::{Error, Param};

impl Param {
    /// The case file's table and key of a [`Config`] parameter (the serde
    /// names of its group and field; `.` descends into an enum's table, `*`
    /// is whichever variant the file names), `None` for a parameter the
    /// builders check. The harness points its messages at this key.
    pub const fn config_key(self) -> Option<(&'static str, &'static str)> {
        Some(match self {
            Param::L0 => ("kernel", "l0_m"),
            Param::ReSmall => ("kernel", "re_small_l0"),
            Param::ReLap => ("kernel", "re_lap_l0"),
            Param::Courant => ("time", "courant"),
            Param::DtMax => ("time", "dt_max_s"),
            Param::BodyCourant => ("time", "body_courant"),
            Param::ContactCourant => ("time", "contact_courant"),
            Param::StepChange => ("time", "step_change"),
            Param::Rho => ("physics", "water_density_kg_m3"),
            Param::Gx => ("physics", "gravity_x_m_s2"),
            Param::Gy => ("physics", "gravity_y_m_s2"),
            Param::Nu => ("physics", "viscosity_m2_s"),
            Param::Beta => ("surface", "beta"),
            Param::SurfaceThreshold => ("surface", "test.distribution.threshold_l0"),
            Param::Compressibility => ("pressure", "compressibility_per_pa"),
            Param::Relaxation => ("pressure", "source.*.relaxation"),
            Param::DensityTime => ("pressure", "source.divergence.density_time_s"),
            Param::OperatorBlend => ("pressure", "operator.projection.blend"),
            Param::Solver => ("linear_solver", "kind"),
            Param::Tolerance => ("linear_solver", "tolerance"),
            Param::MaxIterations => ("linear_solver", "max_iterations"),
            Param::CollisionDistance => ("collision", "distance_l0"),
            Param::CollisionRestitution => ("collision", "restitution"),
            Param::ShiftingCoefficient => ("shifting", "coefficient"),
            _ => return None,
        })
    }
}

fn bad(name: Param, reason: &'static str) -> Error {
    Error::InvalidParameter { name, reason }
}

fn positive(v: f32, name: Param) -> Result<(), Error> {
    if !v.is_finite() {
        return Err(bad(name, "must be finite"));
    }
    if !(v > 0.0) {
        return Err(bad(name, "must be > 0"));
    }
    Ok(())
}

impl Config {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        positive(self.kernel.l0, Param::L0)?;
        if !(self.kernel.re_small.is_finite()
            && self.kernel.re_small > 1.0
            && self.kernel.re_small <= 64.0)
        {
            return Err(bad(Param::ReSmall, "must be in (1, 64] l0"));
        }
        if !(self.kernel.re_lap.is_finite()
            && self.kernel.re_lap > 1.0
            && self.kernel.re_lap <= 64.0)
        {
            return Err(bad(Param::ReLap, "must be in (1, 64] l0"));
        }
        if !(self.surface.beta > 0.0 && self.surface.beta < 1.0) {
            return Err(bad(Param::Beta, "must be in (0, 1)"));
        }
        positive(self.time.courant, Param::Courant)?;
        if self.time.courant > 1.0 {
            return Err(bad(Param::Courant, "must be <= 1"));
        }
        positive(self.time.dt_max, Param::DtMax)?;
        positive(self.physics.rho, Param::Rho)?;
        if !self.physics.gx.is_finite() {
            return Err(bad(Param::Gx, "must be finite"));
        }
        if !self.physics.gy.is_finite() {
            return Err(bad(Param::Gy, "must be finite"));
        }
        if !(self.physics.nu.is_finite() && self.physics.nu >= 0.0) {
            return Err(bad(Param::Nu, "must be finite and >= 0"));
        }
        if !(self.linear_solver.tolerance.is_finite()
            && self.linear_solver.tolerance > 0.0
            && self.linear_solver.tolerance < 1.0)
        {
            return Err(bad(Param::Tolerance, "must be in (0, 1)"));
        }
        if self.linear_solver.max_iterations == 0 {
            return Err(bad(Param::MaxIterations, "must be >= 1"));
        }
        if !(self.pressure.source.relaxation().is_finite()
            && self.pressure.source.relaxation() > 0.0
            && self.pressure.source.relaxation() <= 1.0)
        {
            return Err(bad(Param::Relaxation, "must be in (0, 1]"));
        }
        if !(self.pressure.compressibility.is_finite() && self.pressure.compressibility >= 0.0) {
            return Err(bad(Param::Compressibility, "must be finite and >= 0"));
        }
        if let Some(c) = self.collision {
            if !(c.distance.is_finite() && c.distance > 0.0 && c.distance < 1.0) {
                return Err(bad(Param::CollisionDistance, "must be in (0, 1) l0"));
            }
            if !(c.restitution >= 0.0 && c.restitution <= 1.0) {
                return Err(bad(Param::CollisionRestitution, "must be in [0, 1]"));
            }
        }
        if let SurfaceTest::Distribution { threshold } = self.surface.test {
            if !(threshold.is_finite() && threshold > 0.0) {
                return Err(bad(Param::SurfaceThreshold, "must be > 0 l0"));
            }
        }
        if !(self.time.body_courant.is_finite()
            && self.time.body_courant >= 0.0
            && self.time.body_courant <= 1.0)
        {
            return Err(bad(Param::BodyCourant, "must be in [0, 1]"));
        }
        if !(self.time.contact_courant.is_finite()
            && self.time.contact_courant >= 0.0
            && self.time.contact_courant <= 1.0)
        {
            return Err(bad(Param::ContactCourant, "must be in [0, 1]"));
        }
        if !(self.time.step_change > 0.0 && self.time.step_change <= 1.0) {
            return Err(bad(Param::StepChange, "must be in (0, 1]"));
        }
        if !(self.pressure.source.density_time().is_finite()
            && self.pressure.source.density_time() >= 0.0)
        {
            return Err(bad(Param::DensityTime, "must be finite and >= 0"));
        }
        if let Some(sh) = self.shifting {
            if !(sh.coefficient.is_finite() && sh.coefficient > 0.0 && sh.coefficient <= 0.5) {
                return Err(bad(Param::ShiftingCoefficient, "must be in (0, 0.5]"));
            }
        }
        if let PpeOperator::Projection { blend } = self.pressure.operator {
            if !(0.0..=1.0).contains(&blend) {
                return Err(bad(Param::OperatorBlend, "must be in [0, 1]"));
            }
            if self.linear_solver.kind == LinearSolverKind::PcgSgs {
                return Err(bad(
                    Param::Solver,
                    "the projection operator has no Gauss-Seidel sweep: use pcg or jacobi",
                ));
            }
        }
        let d = &self.domain;
        for (v, name) in [
            (d.xmin, Param::DomainXmin),
            (d.ymin, Param::DomainYmin),
            (d.xmax, Param::DomainXmax),
            (d.ymax, Param::DomainYmax),
        ] {
            if !v.is_finite() {
                return Err(bad(name, "must be finite"));
            }
        }
        if !(d.xmax > d.xmin) {
            return Err(bad(Param::DomainXmax, "must be > domain.xmin"));
        }
        if !(d.ymax > d.ymin) {
            return Err(bad(Param::DomainYmax, "must be > domain.ymin"));
        }
        Ok(())
    }
}
