//! The TOML case files fill the core's builders exactly as the paper's
//! layouts (`PlateCase::paper`, `BlockCase::paper`) do.

mod common;

use harness::casefile::{load, CaseSpec};
use mps_core::cases::{BlockCase, PlateCase};

fn plate() -> harness::casefile::PlateSpec {
    common::shipped_case!("plate.toml", CaseSpec::Plate)
}

fn block() -> harness::casefile::BlockSpec {
    common::shipped_case!("block.toml", CaseSpec::Block)
}

/// Asserts that `a` and `b` agree in each named field, in that order, with
/// the field's name as the message (a function cannot name fields).
macro_rules! same_fields {
    ($a:expr, $b:expr, $($field:ident),+) => {
        $(assert_eq!($a.$field, $b.$field, stringify!($field));)+
    };
}

fn same_config(a: &mps_core::Config, b: &mps_core::Config) {
    assert_eq!(a.kernel.l0, b.kernel.l0, "l0");
    assert_eq!(a.kernel.re_small, b.kernel.re_small, "re_small");
    assert_eq!(a.kernel.re_lap, b.kernel.re_lap, "re_lap");
    assert_eq!(a.surface.beta, b.surface.beta, "beta");
    assert_eq!(a.time.courant, b.time.courant, "courant");
    assert_eq!(a.time.dt_max, b.time.dt_max, "dt_max");
    assert_eq!(a.physics.rho, b.physics.rho, "rho");
    assert_eq!(a.physics.gx, b.physics.gx, "gx");
    assert_eq!(a.physics.gy, b.physics.gy, "gy");
    assert_eq!(a.physics.nu, b.physics.nu, "nu");
    assert_eq!(a.pressure.gradient, b.pressure.gradient, "gradient");
    assert_eq!(
        a.pressure.clamp_negative, b.pressure.clamp_negative,
        "clamp_negative"
    );
    assert_eq!(a.linear_solver.kind, b.linear_solver.kind, "solver");
    assert_eq!(
        a.linear_solver.tolerance, b.linear_solver.tolerance,
        "tolerance"
    );
    assert_eq!(
        a.linear_solver.max_iterations, b.linear_solver.max_iterations,
        "max_iterations"
    );
    assert_eq!(
        a.linear_solver.require_convergence, b.linear_solver.require_convergence,
        "require_convergence"
    );
    assert_eq!(a.pressure.source, b.pressure.source, "source");
    assert_eq!(
        a.pressure.source.relaxation(),
        b.pressure.source.relaxation(),
        "relaxation"
    );
    assert_eq!(
        a.pressure.compressibility, b.pressure.compressibility,
        "compressibility"
    );
    assert_eq!(a.collision, b.collision, "collision");
    assert_eq!(a.domain, b.domain, "domain");
    assert_eq!(a, b);
}

#[test]
fn plate_toml_equals_the_paper_builder() {
    let spec = plate();
    for angle in [0.0f32, 1.0, 2.0, 2.5, 8.0, 10.0] {
        let a = spec.file.case_at(angle);
        let b = PlateCase::paper(angle);
        same_config(&a.config, &b.config);
        same_fields!(a, b, tank, fluid_nx, fluid_ny, plate_nx, plate_ny);
        same_fields!(a, b, angle_deg, velocity, gap, gauges, headroom);
        assert_eq!(a, b);
    }
    // The file's own angle, end time and sweep.
    assert_eq!(spec.case, PlateCase::paper(spec.file.plate.angle_deg));
    assert_eq!(spec.settings.end_time, 0.15);
    assert!(spec.settings.output_interval > 0.0 && spec.settings.output_interval < 0.15);
    assert_eq!(
        spec.file.sweep.angles_deg,
        (0..=10).map(|a| a as f32).collect::<Vec<_>>()
    );
}

#[test]
fn block_toml_equals_the_paper_builder() {
    let spec = block();
    assert_eq!(spec.file.block.densities_kg_m3, vec![500.0, 1000.0, 2000.0]);
    for &d in &[500.0f32, 1000.0, 2000.0, 750.0] {
        let a = spec.file.case_at(d);
        let b = BlockCase::paper(d);
        same_config(&a.config, &b.config);
        same_fields!(a, b, tank, fluid_nx, fluid_ny, block_nx, block_ny);
        same_fields!(a, b, density, gap, headroom);
        assert_eq!(a, b);
    }
    assert_eq!(spec.settings.end_time, 1.5);
    assert!(spec.analysis.floor_clearance_l0 > spec.analysis.bottom_contact_l0);
}

#[test]
fn every_parameter_is_documented_with_a_comment() {
    // Each `key = value` line of the case files carries a comment (on the
    // line or just above it), so that no parameter goes unexplained.
    for f in ["plate.toml", "block.toml"] {
        let text = std::fs::read_to_string(common::cases_dir().join(f)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (k, l) in lines.iter().enumerate() {
            let t = l.trim();
            if t.is_empty() || t.starts_with('#') || t.starts_with('[') {
                continue;
            }
            let commented = t.contains('#') || (k > 0 && lines[k - 1].trim().starts_with('#'));
            assert!(commented, "{f}:{}: `{t}` has no comment", k + 1);
        }
    }
}

/// A key of the solver's tables that a file leaves out takes the core's
/// default (`Config::default()`), and only that key: the file's other
/// values stay.
#[test]
fn a_left_out_solver_key_takes_the_core_default() {
    let text = std::fs::read_to_string(common::cases_dir().join("plate.toml")).unwrap();
    let cut: String = text
        .lines()
        .filter(|l| !l.starts_with("beta = ") && !l.starts_with("kind = \"pcg_coarse\""))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(cut, text);
    let dir = std::env::temp_dir().join(format!("mps-left-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("plate.toml");
    std::fs::write(&p, cut).unwrap();
    let CaseSpec::Plate(s) = load(&p).unwrap() else {
        panic!("not a plate case")
    };
    std::fs::remove_dir_all(&dir).unwrap();
    let (got, full, default) = (
        s.file.config,
        plate().file.config,
        mps_core::Config::default(),
    );
    assert_eq!(got.surface.beta, default.surface.beta);
    assert_eq!(got.linear_solver.kind, default.linear_solver.kind);
    assert_ne!(full.linear_solver.kind, default.linear_solver.kind);
    assert_eq!(got.kernel, full.kernel);
    assert_eq!(got.pressure, full.pressure);
    assert_eq!(got.linear_solver.tolerance, full.linear_solver.tolerance);
}
