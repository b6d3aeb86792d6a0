//! `harness converge <plate|block|dambreak>`: the same case at `l0`,
//! `l0/sqrt(2)` and `l0/2` (Courant number of the case file), and at the
//! base `l0` with the Courant numbers (of the fluid and of the bodies)
//! halved and quartered, with the quantity of interest per run and the
//! observed change between successive runs of each series.
//!
//! Scaling. Particle counts per side (fluid, tank, body) are multiplied by
//! the refinement factor `f` and rounded; the gap, the headroom, the gauge
//! positions and the speeds stay in metres and m/s. Wall and dummy layer
//! counts stay (they are counted in `l0`, as the kernel radii are). The dam
//! break keeps `a` = 0.1 m exactly: `l0 = a / round(f width)`. The time-step
//! cap `dt_max` is scaled with `C l0` (divided by `f` and by the Courant
//! divisor), so that the step follows the Courant number in every run.

use crate::casefile::BlockAnalysis;
use crate::error::HarnessError;
use crate::output::progress::{hms, Slot};
use crate::run::validation::{self, run_block, run_dam_break, run_plate, FrontRule, Task};
use crate::sizes;
use mps_core::cases::{BlockCase, DamBreakCase, PlateCase, Tank, WedgeCase};
use mps_core::Config;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// One run of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Label in the table.
    pub label: &'static str,
    /// Resolution refinement: `l0 / f`.
    pub factor: f64,
    /// Courant divisor: `C / d`.
    pub courant_div: f64,
}

/// The five runs: three resolutions, two more Courant numbers.
pub const VARIANTS: [Variant; 5] = [
    Variant {
        label: "l0",
        factor: 1.0,
        courant_div: 1.0,
    },
    Variant {
        label: "l0/sqrt(2)",
        factor: std::f64::consts::SQRT_2,
        courant_div: 1.0,
    },
    Variant {
        label: "l0/2",
        factor: 2.0,
        courant_div: 1.0,
    },
    Variant {
        label: "C/2",
        factor: 1.0,
        courant_div: 2.0,
    },
    Variant {
        label: "C/4",
        factor: 1.0,
        courant_div: 4.0,
    },
];

/// The two series, as indices into [`VARIANTS`], successive pairs compared.
pub const SERIES: [(&str, [usize; 3]); 2] =
    [("resolution", [0, 1, 2]), ("Courant number", [0, 3, 4])];

fn count(n: u32, f: f64) -> u32 {
    ((n as f64 * f).round() as u32).max(1)
}

fn count16(n: u16, f: f64) -> u16 {
    ((n as f64 * f).round().min(u16::MAX as f64) as u16).max(1)
}

fn scaled_config(c: &Config, l0: f32, v: &Variant) -> Config {
    let mut c = *c;
    let f = c.kernel.l0 as f64 / l0 as f64;
    c.kernel.l0 = l0;
    c.time.courant = (c.time.courant as f64 / v.courant_div) as f32;
    // The bodies' Courant number binds at the contact: it is divided too.
    c.time.body_courant = (c.time.body_courant as f64 / v.courant_div) as f32;
    c.time.contact_courant = (c.time.contact_courant as f64 / v.courant_div) as f32;
    c.time.dt_max = (c.time.dt_max as f64 / (f * v.courant_div)) as f32;
    c
}

/// `*c` with what the plate, wedge and block layouts scale alike scaled to
/// `v` ([`scale_layout`]); a macro, as the three cases are distinct types
/// with the same fields.
macro_rules! scaled_layout {
    ($c:expr, $v:expr) => {{
        let mut o = *$c;
        scale_layout(
            &mut o.config,
            &mut o.tank,
            &mut o.fluid_nx,
            &mut o.fluid_ny,
            $v,
        );
        o
    }};
}

/// The plate case at a variant.
pub fn scale_plate(c: &PlateCase, v: &Variant) -> PlateCase {
    let mut o = scaled_layout!(c, v);
    o.plate_nx = count16(c.plate_nx, v.factor);
    o.plate_ny = count16(c.plate_ny, v.factor);
    o
}

/// The wedge case at a variant: the tank and the water scaled as the
/// plate's, the wedge kept `half_width` (m) wide (its faces' particles from
/// the new spacing).
pub fn scale_wedge(c: &WedgeCase, v: &Variant, half_width: f32) -> WedgeCase {
    let mut o = scaled_layout!(c, v);
    o.face_particles =
        crate::casefile::WedgeFile::face_particles(half_width, o.config.kernel.l0, o.deadrise_deg);
    o
}

/// The block case at a variant.
pub fn scale_block(c: &BlockCase, v: &Variant) -> BlockCase {
    let mut o = scaled_layout!(c, v);
    o.block_nx = count16(c.block_nx, v.factor);
    o.block_ny = count16(c.block_ny, v.factor);
    o
}

/// What the plate and block layouts scale alike: `l0` and the time step,
/// the tank and the fluid block (counts rounded).
fn scale_layout(config: &mut Config, tank: &mut Tank, nx: &mut u32, ny: &mut u32, v: &Variant) {
    let f = v.factor;
    let l0 = (config.kernel.l0 as f64 / f) as f32;
    *config = scaled_config(config, l0, v);
    tank.inner_width = count(tank.inner_width, f);
    tank.side_height = count(tank.side_height, f);
    *nx = count(*nx, f);
    *ny = count(*ny, f);
}

/// The dam break at a variant (`a` kept).
pub fn scale_dam_break(c: &DamBreakCase, v: &Variant) -> DamBreakCase {
    let mut o = *c;
    o.width = count(c.width, v.factor);
    let l0 = (c.a() as f64 / o.width as f64) as f32;
    o.config = scaled_config(&c.config, l0, v);
    o
}

/// What the study is run on.
#[derive(Debug, Clone)]
pub enum Study {
    /// The plate at an angle; the quantity is the overall Cp.
    Plate(PlateCase),
    /// The block at a density; the quantity is the impact peak (Pa).
    Block(BlockCase, BlockAnalysis),
    /// The dam break; the quantity is Z at T = 2 (and the RMS deviation).
    DamBreak(DamBreakCase, FrontRule, f64, Vec<(f64, f64)>),
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The variant.
    pub variant: Variant,
    /// `l0` (m).
    pub l0: f64,
    /// Courant number.
    pub courant: f64,
    /// Time-step cap (s).
    pub dt_max: f64,
    /// Particles.
    pub particles: usize,
    /// Capacity alias used.
    pub capacity: &'static str,
    /// Steps.
    pub steps: u32,
    /// Wall time of the time loop (s).
    pub wall: f64,
    /// The quantity of interest.
    pub value: f64,
    /// A second figure (plate: t_peak s; block: t_peak s; dam break: RMS %).
    pub extra: f64,
    /// Resolution description.
    pub layout: String,
    /// Plate only: the transducer Cp at each of [`TIME_CONSTANTS`], from
    /// the same run (empty for the other studies).
    pub by_tau: Vec<f64>,
}

/// Low-pass time constants (s) at which `converge plate` also reads the
/// transducer, from the same runs: how the convergence of the reported Cp
/// depends on the bandwidth the case file states.
pub const TIME_CONSTANTS: [f64; 4] = [1.0e-4, 2.0e-4, 3.0e-4, 5.0e-4];

impl Study {
    /// Name of the quantity.
    pub fn quantity(&self) -> &'static str {
        match self {
            Study::Plate(_) => "transducer Cp (max over gauges)",
            Study::Block(..) => "impact peak (Pa)",
            Study::DamBreak(..) => "Z at T = 2",
        }
    }
    /// Name of the extra figure.
    pub fn extra_name(&self) -> &'static str {
        match self {
            Study::Plate(_) => "raw Cp",
            Study::Block(..) => "t_peak (s)",
            Study::DamBreak(..) => "RMS dev. T<=3 (%)",
        }
    }
    /// Particles of a variant.
    pub fn need(&self, v: &Variant) -> u64 {
        match self {
            Study::Plate(c) => scale_plate(c, v).need().total(),
            Study::Block(c, _) => scale_block(c, v).need().total(),
            Study::DamBreak(c, ..) => scale_dam_break(c, v).need().total(),
        }
    }
    /// The layout of a variant in words.
    pub fn layout(&self, v: &Variant) -> String {
        match self {
            Study::Plate(c) => {
                let s = scale_plate(c, v);
                format!(
                    "fluid {}x{}, plate {}x{}, tank {} wide",
                    s.fluid_nx, s.fluid_ny, s.plate_nx, s.plate_ny, s.tank.inner_width
                )
            }
            Study::Block(c, _) => {
                let s = scale_block(c, v);
                format!(
                    "fluid {}x{}, block {}x{}, tank {}x{}",
                    s.fluid_nx,
                    s.fluid_ny,
                    s.block_nx,
                    s.block_ny,
                    s.tank.inner_width,
                    s.tank.side_height
                )
            }
            Study::DamBreak(c, ..) => {
                let s = scale_dam_break(c, v);
                format!(
                    "column {}x{}, tank {} long",
                    s.width,
                    2 * s.width,
                    s.width * s.tank_widths
                )
            }
        }
    }
    fn config(&self, v: &Variant) -> Config {
        match self {
            Study::Plate(c) => scale_plate(c, v).config,
            Study::Block(c, _) => scale_block(c, v).config,
            Study::DamBreak(c, ..) => scale_dam_break(c, v).config,
        }
    }
    /// Checks every variant (configuration and capacity) before anything runs.
    pub fn check(&self) -> Result<(), HarnessError> {
        for v in &VARIANTS {
            self.config(v).validate().map_err(|e| {
                HarnessError::input(format!("converge {}: invalid scaled case: {e}", v.label))
            })?;
            let need = self.need(v);
            if sizes::fitting(need).is_none() {
                return Err(HarnessError::input(format!(
                    "converge {}: {need} particles exceed the largest compiled capacity {} (harness::sizes)",
                    v.label,
                    sizes::LARGEST
                )));
            }
        }
        Ok(())
    }
    /// The tasks, one per variant.
    pub fn tasks(&self, prefix: &str, end: f64) -> Vec<Task<Row>> {
        VARIANTS
            .iter()
            .map(|v| {
                let v = *v;
                let name = format!("{prefix} {}", v.label);
                let cfg = self.config(&v);
                let layout = self.layout(&v);
                let need = self.need(&v);
                let cost = need as f64 * v.factor * v.factor * v.courant_div;
                let base = move |stats: &validation::RunStats,
                                 value: f64,
                                 extra: f64,
                                 by_tau: Vec<f64>| Row {
                    variant: v,
                    l0: cfg.kernel.l0 as f64,
                    courant: cfg.time.courant as f64,
                    dt_max: cfg.time.dt_max as f64,
                    particles: stats.counts.total(),
                    capacity: stats.capacity.1,
                    steps: stats.steps,
                    wall: stats.wall_seconds,
                    value,
                    extra,
                    layout: layout.clone(),
                    by_tau,
                };
                let study = self.clone();
                Task::named(
                    name,
                    end,
                    cost,
                    move |slot: &Slot, name: &str| match study {
                        Study::Plate(c) => {
                            let r = run_plate(scale_plate(&c, &v), end, name, slot)?;
                            let by_tau = TIME_CONSTANTS.iter().map(|&t| r.cp_with_tau(t)).collect();
                            Ok(base(&r.stats, r.cp(), r.raw_cp(), by_tau))
                        }
                        Study::Block(c, a) => {
                            let r = run_block(scale_block(&c, &v), a, end, name, slot)?;
                            Ok(base(
                                &r.stats,
                                r.impact_peak as f64,
                                r.impact_time as f64,
                                vec![],
                            ))
                        }
                        Study::DamBreak(c, rule, t_max, data) => {
                            let r = run_dam_break(
                                scale_dam_break(&c, &v),
                                rule,
                                end,
                                name,
                                slot,
                                None,
                                Default::default(),
                            )?;
                            let nd = r.nondimensional();
                            let z2 = crate::analysis::dam_break::interpolate(&nd, 2.0)
                                .unwrap_or(f64::NAN);
                            let rms =
                                crate::analysis::dam_break::front_deviation(&nd, &data, t_max)
                                    .map(|d| d.rms_relative_percent)
                                    .unwrap_or(f64::NAN);
                            Ok(base(&r.stats, z2, rms, vec![]))
                        }
                    },
                )
            })
            .collect()
    }
}

/// Relative change from `a` to `b` (%).
pub fn change_percent(a: f64, b: f64) -> f64 {
    100.0 * (b - a) / a
}

/// The text table's columns: width, and whether the cell is left-aligned
/// (the Markdown table aligns the same ones left).
const TEXT_COLUMNS: [(usize, bool); 11] = [
    (11, true),
    (8, false),
    (6, false),
    (9, false),
    (36, true),
    (9, false),
    (11, true),
    (6, false),
    (8, false),
    (14, false),
    (12, false),
];

/// A line of the text table: each cell padded to its column.
fn text_line<S: AsRef<str>>(cells: &[S; 11]) -> String {
    let mut o = String::from(" ");
    for (c, &(w, left)) in cells.iter().zip(&TEXT_COLUMNS) {
        let c = c.as_ref();
        let _ = if left {
            write!(o, " {c:<w$}")
        } else {
            write!(o, " {c:>w$}")
        };
    }
    o
}

/// A row's cells, as both the text and the Markdown table show them.
fn cells(r: &Row) -> [String; 11] {
    [
        r.variant.label.to_string(),
        format!("{:.4}", r.l0 * 1e3),
        format!("{:.3}", r.courant),
        format!("{:.2e}", r.dt_max),
        r.layout.clone(),
        r.particles.to_string(),
        r.capacity.to_string(),
        r.steps.to_string(),
        hms(r.wall),
        format!("{:.4}", r.value),
        format!("{:.4}", r.extra),
    ]
}

/// The table as text, Markdown and JSON.
pub fn table(title: &str, study: &Study, rows: &[Row], end: f64) -> (String, String, Value) {
    let mut t = String::new();
    let mut md = String::new();
    let _ = writeln!(t, "{title}: end time {end} s");
    let _ = writeln!(
        md,
        "| run | l0 (mm) | C | dt_max (s) | layout | particles | solver | steps | wall | {} | {} |\n| --- | ---: | ---: | ---: | --- | ---: | --- | ---: | ---: | ---: | ---: |",
        study.quantity(),
        study.extra_name()
    );
    let quantity = study.quantity().split(' ').next().unwrap_or("");
    let _ = writeln!(
        t,
        "{}",
        text_line(&[
            "run",
            "l0 (mm)",
            "C",
            "dt_max",
            "layout",
            "particles",
            "solver",
            "steps",
            "wall",
            quantity,
            "extra",
        ])
    );
    for r in rows {
        let c = cells(r);
        let _ = writeln!(t, "{}", text_line(&c));
        let _ = writeln!(md, "| {} |", c.join(" | "));
    }
    let _ = writeln!(
        t,
        "  ({}; extra = {})",
        study.quantity(),
        study.extra_name()
    );
    let mut changes = Vec::new();
    let _ = writeln!(md);
    for (name, idx) in SERIES {
        let mut line = format!("  {name}:");
        let mut mdl = format!("- {name}:");
        for w in idx.windows(2) {
            let (a, b) = (&rows[w[0]], &rows[w[1]]);
            let c = change_percent(a.value, b.value);
            let step = format!(
                "{} -> {}: {:.4} -> {:.4} ({:+.1} %)",
                a.variant.label, b.variant.label, a.value, b.value, c
            );
            let _ = write!(line, "  {step}");
            let _ = write!(mdl, " {step};");
            changes.push(json!({"series": name, "from": a.variant.label, "to": b.variant.label, "from_value": a.value, "to_value": b.value, "change_percent": c}));
        }
        let _ = writeln!(t, "{line}");
        let _ = writeln!(md, "{}", mdl.trim_end_matches(';'));
    }
    let by_tau = by_tau_table(rows);
    if !by_tau.is_empty() {
        let _ = write!(t, "{by_tau}");
        let _ = write!(md, "\n```text\n{by_tau}```\n");
    }
    let j = json!({
        "title": title,
        "end_time_s": end,
        "quantity": study.quantity(),
        "extra": study.extra_name(),
        "runs": rows.iter().map(|r| json!({
            "run": r.variant.label, "l0_m": r.l0, "courant": r.courant, "dt_max_s": r.dt_max, "layout": r.layout,
            "particles": r.particles, "solver": r.capacity, "steps": r.steps, "wall_s": r.wall,
            "value": r.value, "extra": r.extra,
            "cp_by_time_constant": r.by_tau.iter().zip(TIME_CONSTANTS).map(|(cp, tau)| json!({"time_constant_s": tau, "cp": cp})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "changes": changes,
    });
    (t, md, j)
}

/// The transducer Cp of every run at each of [`TIME_CONSTANTS`], with the
/// change along each series (empty unless every row has them).
fn by_tau_table(rows: &[Row]) -> String {
    let mut o = String::new();
    if rows.is_empty() || rows.iter().any(|r| r.by_tau.len() != TIME_CONSTANTS.len()) {
        return o;
    }
    let _ = writeln!(
        o,
        "  transducer Cp had the low-pass time constant been (same runs):"
    );
    let _ = write!(o, "  {:<11}", "run");
    for tau in TIME_CONSTANTS {
        let _ = write!(o, " {:>10}", format!("{} ms", tau * 1e3));
    }
    let _ = writeln!(o);
    for r in rows {
        let _ = write!(o, "  {:<11}", r.variant.label);
        for v in &r.by_tau {
            let _ = write!(o, " {v:>10.2}");
        }
        let _ = writeln!(o);
    }
    for (name, idx) in SERIES {
        for w in idx.windows(2) {
            let (a, b) = (&rows[w[0]], &rows[w[1]]);
            let _ = write!(
                o,
                "  {:<11}",
                format!("{}->{}", a.variant.label, b.variant.label)
            );
            for k in 0..TIME_CONSTANTS.len() {
                let _ = write!(o, " {:>+9.1}%", change_percent(a.by_tau[k], b.by_tau[k]));
            }
            let _ = writeln!(o, "  ({name})");
        }
    }
    o
}

/// CSV of the table.
pub fn csv(rows: &[Row]) -> String {
    let mut o =
        String::from("run,l0_m,courant,dt_max_s,particles,solver,steps,wall_s,value,extra\n");
    for r in rows {
        let _ = writeln!(
            o,
            "{},{},{},{},{},{},{},{},{},{}",
            r.variant.label,
            r.l0,
            r.courant,
            r.dt_max,
            r.particles,
            r.capacity,
            r.steps,
            r.wall,
            r.value,
            r.extra
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_keeps_metres_and_rounds_counts() {
        let c = PlateCase::paper_square(2.0);
        let s = scale_plate(&c, &VARIANTS[2]);
        assert_eq!(
            (s.fluid_nx, s.fluid_ny, s.plate_nx, s.plate_ny),
            (200, 200, 120, 10)
        );
        assert_eq!(s.gauges, c.gauges);
        assert_eq!(s.gap, c.gap);
        assert!((s.config.kernel.l0 - 0.0005).abs() < 1e-9);
        assert!((s.config.time.dt_max - 2.5e-4).abs() < 1e-9);
        assert_eq!(s.need().total(), 43_632);
        let s = scale_plate(&c, &VARIANTS[1]);
        assert_eq!((s.fluid_nx, s.plate_nx, s.plate_ny), (141, 85, 7));
        assert_eq!(s.need().total(), 22_200);
        let s = scale_plate(&c, &VARIANTS[4]);
        assert_eq!(s.fluid_nx, 100);
        assert!((s.config.time.courant - 0.05).abs() < 1e-7);
        // The paper's triangular pool at l0/2: 100 x 100 l0 of water and
        // walls 108 l0 high become 186 columns, 215 rows and 232 wall rows.
        let t = scale_plate(&PlateCase::paper(2.0), &VARIANTS[2]);
        let p = t.pool().unwrap();
        assert_eq!((p.columns, p.rows, p.side_rows), (186, 215, 232));
        assert_eq!(t.need().total(), 43_713);
        let d = scale_dam_break(&DamBreakCase::standard(), &VARIANTS[1]);
        assert_eq!(d.width, 28);
        assert!((d.a() - 0.1).abs() < 1e-6);
        // Triangular pool at l0/2: 100 x 100 l0 of water and walls 168 l0
        // high become 93 columns, 107 rows and 181 wall rows; 3 wall layers
        // (not scaled) and a 20 x 20 block.
        let b = scale_block(&BlockCase::paper(2000.0), &VARIANTS[2]);
        let p = b.pool().unwrap();
        assert_eq!((p.columns, p.rows, p.side_rows), (93, 107, 181));
        assert_eq!(b.need().total(), 11_679);
    }
}
