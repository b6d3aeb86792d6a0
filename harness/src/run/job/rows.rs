//! The per-step rows of a run: what gauges.csv holds and the energy summary read from them.

use super::*;

/// One row of the time series.
pub(crate) struct Row {
    pub(super) r: StepReport,
    pub(super) gauges: Vec<f32>,
    pub(super) readings: Vec<f32>,
    pub(super) body: [f32; 6],
    pub(super) energy: mps_core::Energy,
}

pub(crate) fn row_of<const N: usize, const M: usize>(
    s: &Solver<N, M>,
    r: StepReport,
    body: usize,
) -> Row {
    let b = s.bodies()[body];
    Row {
        r,
        gauges: s.gauges().iter().map(|g| g.value).collect(),
        readings: s.gauges().iter().map(|g| g.reading).collect(),
        body: [b.cx, b.cy, b.angle, b.vx, b.vy, b.omega],
        energy: s.energy(),
    }
}

pub(crate) fn csv(rows: &[Row], ngauges: usize) -> String {
    let mut o = String::with_capacity(rows.len() * 160);
    o.push_str(&crate::output::csv_run_line());
    o.push_str("time_s,dt_s,ppe_iterations,ppe_residual,ppe_converged,u_max_m_s,surface_particles,surface_enclosed,pressures_clamped,out_of_domain");
    for g in 0..ngauges {
        let _ = write!(o, ",gauge{g}_pa");
    }
    for g in 0..ngauges {
        let _ = write!(o, ",gauge{g}_sensor_pa");
    }
    o.push_str(",body_x_m,body_y_m,body_angle_rad,body_vx_m_s,body_vy_m_s,body_omega_rad_s");
    for c in ENERGY_COLUMNS {
        let _ = write!(o, ",{c}");
    }
    o.push('\n');
    let e0 = rows.first().map(|r| r.energy).unwrap_or_default();
    for row in rows {
        let r = &row.r;
        let _ = write!(
            o,
            "{},{},{},{},{},{},{},{},{},{}",
            r.time,
            r.dt,
            r.iterations,
            r.residual,
            r.converged as u8,
            r.u_max,
            r.surface,
            r.surface_enclosed,
            r.clamped,
            r.out_of_domain
        );
        for g in row.gauges.iter().chain(row.readings.iter()) {
            let _ = write!(o, ",{g}");
        }
        for b in &row.body {
            let _ = write!(o, ",{b}");
        }
        let e = &row.energy;
        let w = &e.work;
        for v in [
            e.fluid_kinetic,
            e.fluid_potential,
            e.bodies_kinetic,
            e.bodies_potential,
            w.forced,
            w.gravity,
            w.pressure,
            w.collision,
            w.shifting,
            e.excess_over(&e0),
        ] {
            let _ = write!(o, ",{v}");
        }
        o.push('\n');
    }
    o
}

pub(crate) fn energy_summary(rows: &[Row]) -> EnergySummary {
    let initial = rows[0].energy;
    let (mut excess_max, mut excess_t) = (f64::NEG_INFINITY, 0.0f32);
    for row in rows {
        let e = row.energy.excess_over(&initial);
        if e > excess_max {
            excess_max = e;
            excess_t = row.r.time;
        }
    }
    EnergySummary {
        initial,
        last: rows[rows.len() - 1].energy,
        excess_max,
        excess_t,
    }
}
