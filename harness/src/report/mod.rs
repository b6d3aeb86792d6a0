//! End-of-run reports: the printed tables beside the reference rows and the
//! JSON summaries, formatted from what the runs and [`crate::analysis`]
//! computed (the sweep's trend and the block's density fit are
//! [`crate::analysis::trend`]'s).

mod block;
pub mod dam_break;
pub mod hydrostatic;
mod plate;
pub mod sweep_table;
pub mod wedge;

pub use block::{block_all_report, block_report, paper_state};
pub use plate::plate_report;

use crate::analysis::cp::{deviation_percent, plate_cps, plate_raw_cps};
use crate::analysis::reference::Reference;
use crate::analysis::wagner_plate::{GaugeReference, PlateReference, REFERENCE_NAME};
use crate::run::job::{shown, BlockOutcome, FinalState, Outcome, PlateOutcome, Specific};
use mps_core::config::{GradientForm, PpeOperator, Source, SurfaceTest};
use mps_core::{Config, LinearSolverKind};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// A JSON number, or the string `"inf"`/`"-inf"`/`"nan"` for what JSON cannot hold.
pub fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else if v.is_nan() {
        json!("nan")
    } else if v > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

/// Rewrites every number that is exactly an `f32` in its shortest `f32`
/// form (`0.97`, not `0.9700000286102295`): the solver's values are `f32`,
/// and JSON would otherwise show their binary expansion.
pub fn tidy(v: &mut Value) {
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                if n.is_f64() && x.is_finite() && (x as f32) as f64 == x {
                    if let Ok(y) = format!("{}", x as f32).parse::<f64>() {
                        if let Some(m) = serde_json::Number::from_f64(y) {
                            *n = m;
                        }
                    }
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(tidy),
        Value::Object(o) => o.iter_mut().for_each(|(_, v)| tidy(v)),
        _ => {}
    }
}

pub(crate) fn ref_cp_text(v: f64) -> String {
    if v.is_infinite() {
        "inf".into()
    } else {
        format!("{v:.2}")
    }
}

/// The configuration as JSON, flat, keyed as the case files were before
/// their solver tables were grouped (kept: summaries compare across versions).
pub fn config_json(c: &Config) -> Value {
    json!({
        "l0_m": c.kernel.l0, "re_small_l0": c.kernel.re_small, "re_lap_l0": c.kernel.re_lap, "beta": c.surface.beta,
        "courant": c.time.courant, "dt_max_s": c.time.dt_max, "water_density_kg_m3": c.physics.rho,
        "gravity_x_m_s2": c.physics.gx, "gravity_y_m_s2": c.physics.gy, "viscosity_m2_s": c.physics.nu,
        "gradient": match c.pressure.gradient { GradientForm::Stabilised => "stabilised", GradientForm::Printed => "printed", GradientForm::Pairwise => "pairwise" },
        "surface_test": match c.surface.test { SurfaceTest::NumberDensity => "number_density", SurfaceTest::Distribution { .. } => "distribution", SurfaceTest::Enclosure => "enclosure" },
        "surface_threshold_l0": match c.surface.test { SurfaceTest::Distribution { threshold } => Some(threshold), _ => None },
        "clamp_negative_pressure": c.pressure.clamp_negative,
        "linear_solver": match c.linear_solver.kind {
            LinearSolverKind::Pcg => "pcg", LinearSolverKind::PcgSgs => "pcg_sgs", LinearSolverKind::PcgCoarse => "pcg_coarse", LinearSolverKind::Jacobi => "jacobi",
        },
        "tolerance": c.linear_solver.tolerance,
        "max_iterations": c.linear_solver.max_iterations, "require_convergence": c.linear_solver.require_convergence,
        "ppe_source": match c.pressure.source { Source::Density { .. } => "density", Source::Mixed { .. } => "mixed", Source::Divergence { .. } => "divergence" },
        "ppe_operator": match c.pressure.operator { PpeOperator::Laplacian => "laplacian", PpeOperator::Projection { .. } => "projection" },
        "projection_blend": match c.pressure.operator { PpeOperator::Laplacian => None, PpeOperator::Projection { blend } => Some(blend) },
        "relaxation": c.pressure.source.relaxation(),
        "compressibility_per_pa": c.pressure.compressibility,
        "collision": c.collision.map(|k| json!({"distance_l0": k.distance, "restitution": k.restitution})),
    })
}

fn run_json(o: &Outcome) -> Value {
    json!({
        "end_time_s": o.end_time, "time_s": o.time, "steps": o.steps, "wall_seconds": o.wall_seconds,
        "unconverged_ppe_solves": o.unconverged, "max_ppe_iterations": o.max_iterations,
        "fluid_particles_out_of_domain": o.out_of_domain,
        "fluid_lost_warning": o.fluid_lost,
        "energy_j_m": energy_json(&o.energy),
        "health": health_json(&o.health),
        "run_id": crate::run_id(),
    })
}

/// A run's health verdict as JSON ([`crate::run::health`]).
pub fn health_json(h: &crate::run::health::Verdict) -> Value {
    json!({
        "healthy": h.healthy, "reason": h.reason,
        "speed_scale_m_s": h.speed_scale, "speed_limit_m_s": h.speed_limit, "speed_max_m_s": h.speed_max,
        "dt_floor_s": h.dt_floor, "dt_min_s": num(h.dt_min),
        "energy_limit_j_m": h.energy_limit, "energy_created_max_j_m": num(h.energy_excess_max),
    })
}

fn energy_json(e: &crate::run::job::EnergySummary) -> Value {
    let state = |x: &mps_core::Energy| {
        json!({
            "fluid_kinetic": x.fluid_kinetic, "fluid_potential": x.fluid_potential,
            "bodies_kinetic": x.bodies_kinetic, "bodies_potential": x.bodies_potential,
            "work_forced": x.work.forced, "work_gravity": x.work.gravity,
            "work_pressure": x.work.pressure, "work_collision": x.work.collision,
            "work_shifting": x.work.shifting,
        })
    };
    json!({
        "initial": state(&e.initial), "final": state(&e.last),
        "excess_max": e.excess_max, "excess_max_time_s": e.excess_t,
        "excess_final": e.last.excess_over(&e.initial),
    })
}

/// One line of the energy budget: what the forced bodies put in, what the
/// fluid and bodies hold, and the largest excess (energy the scheme created).
pub fn energy_line(e: &crate::run::job::EnergySummary) -> String {
    let (i, l) = (&e.initial, &e.last);
    format!(
        "  energy (J/m): start {:.4}, end {:.4} (fluid kinetic {:.4}), work of forced bodies {:+.4}, pressure correction {:+.4}; largest excess over start + work {:+.4} at t = {:.4} s",
        i.total(),
        l.total(),
        l.fluid_kinetic,
        l.work.forced - i.work.forced,
        l.work.pressure - i.work.pressure,
        e.excess_max,
        e.excess_t
    )
}

fn counts_json(o: &Outcome) -> Value {
    let c = &o.counts;
    json!({"total": c.total(), "fluid": c.fluid, "rigid": c.rigid, "wall": c.wall, "dummy": c.dummy})
}

fn outputs_json(o: &Outcome) -> Value {
    json!({
        "timeseries_csv": shown(&o.timeseries), "pressure_plot_svg": shown(&o.plot),
        "vtk_collection_pvd": shown(&o.pvd), "vtk_snapshots": o.snapshots,
        "summary_json": shown(&o.out_dir.join("summary.json")),
        "snapshot_figures": o.figures.iter().map(|f| shown(f)).collect::<Vec<_>>(),
    })
}

/// A run's PPE solves that did not converge, the most iterations of one,
/// and the fluid particles that left the domain, as every run's summary
/// line words them.
pub(crate) fn ppe_phrase(unconverged: u32, max_iterations: u32, out_of_domain: u32) -> String {
    format!("PPE: {unconverged} unconverged solve(s), at most {max_iterations} iterations; {out_of_domain} fluid particle(s) left the domain")
}

fn run_line(o: &Outcome) -> String {
    let health = match &o.health.reason {
        Some(why) => format!("\n  UNHEALTHY (kept going: [output] allow_unhealthy): {why}"),
        None => String::new(),
    };
    format!(
        "  simulated {:.4} s in {} steps ({:.1} s wall); {}{}{health}\n{}",
        o.time,
        o.steps,
        o.wall_seconds,
        ppe_phrase(o.unconverged, o.max_iterations, o.out_of_domain),
        if o.fluid_lost {
            " (warning: more than 5 % of the fluid)"
        } else {
            ""
        },
        energy_line(&o.energy)
    )
}

fn outputs_line(o: &Outcome) -> String {
    let figs: Vec<String> = o.figures.iter().map(|f| shown(f)).collect();
    format!(
        "  outputs: {}, {}, {}, {} ({} VTK snapshots in {}); figures: {}; `harness view {}` writes a viewer",
        shown(&o.timeseries),
        shown(&o.out_dir.join("summary.json")),
        shown(&o.plot),
        shown(&o.pvd),
        o.snapshots,
        shown(&o.out_dir.join("vtk")),
        if figs.is_empty() { "none".to_string() } else { figs.join(", ") },
        shown(&o.out_dir)
    )
}

/// The like-for-like reference of a plate run (`None` with the reason
/// when it cannot be computed for the case).
pub type Like<'a> = Result<&'a PlateReference, &'a str>;

/// The specific part of an outcome as a plate, if it is one.
pub fn as_plate(o: &Outcome) -> Option<&PlateOutcome> {
    match &o.specific {
        Specific::Plate(p) => Some(p),
        _ => None,
    }
}

/// The specific part of an outcome as a block, if it is one.
pub fn as_block(o: &Outcome) -> Option<&BlockOutcome> {
    match &o.specific {
        Specific::Block(b) => Some(b),
        _ => None,
    }
}

/// A summary as pretty JSON (numbers tidied, see [`tidy`]), one trailing
/// newline.
pub fn pretty(v: &serde_json::Value) -> String {
    let mut v = v.clone();
    tidy(&mut v);
    let mut s = serde_json::to_string_pretty(&v).unwrap_or_else(|_| "{}".into());
    s.push('\n');
    s
}
