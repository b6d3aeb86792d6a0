//! Energy consistency of the default scheme (see `mps_core::energy`): in
//! the 0-degree plate impact and in the dam break, the mechanical energy of
//! the fluid (and free bodies) never exceeds its initial value plus the
//! work the forced bodies did on it by more than a stated tolerance.
//!
//! The runs are the paper's plate case and the dam break scaled down (fewer,
//! larger particles; every length in metres kept) so that the test stays
//! short; the scheme is the default one of `Config::default()`, with the
//! two-level PPE preconditioner of the case files.
mod common;
use common::big_stack;
use mps_core::cases::{build_dam_break, build_plate, DamBreakCase};
use mps_core::{Energy, LinearSolverKind, Solver};

/// Tolerance on the energy created: this fraction of the work done by the
/// forced bodies, plus `ABS_TOL` (J/m) for the f32 round-off of the sums.
const REL_TOL: f64 = 0.02;
/// Absolute part of the tolerance (J/m): 1e-4 of the dam break's initial
/// potential energy, far below any physical energy of these runs.
const ABS_TOL: f64 = 2.0e-3;

/// Runs `steps` of `s` (or up to `t_end`) and returns (largest excess,
/// its time, work of the forced bodies at the end, initial energy, largest
/// fluid kinetic energy).
fn budget<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    t_end: f32,
) -> (f64, f32, f64, Energy, f64) {
    let e0 = s.energy();
    let (mut worst, mut t_worst, mut ke_max) = (f64::NEG_INFINITY, 0.0f32, 0.0f64);
    while s.time() < t_end {
        s.step().unwrap();
        let e = s.energy();
        let x = e.excess_over(&e0);
        if x > worst {
            worst = x;
            t_worst = s.time();
        }
        ke_max = ke_max.max(e.fluid_kinetic);
    }
    let w = s.energy().work.forced - e0.work.forced;
    (worst, t_worst, w, e0, ke_max)
}

type Small = Solver<2600, { 2600 * mps_core::ENTRIES_PER_PARTICLE }>;

#[test]
fn plate_impact_creates_no_energy() {
    let (worst, t, w, e0, ke) = big_stack(|| {
        // The paper's 0-degree plate case at l0 = 2.5 mm, touching the water
        // from the start.
        let mut c = common::small_plate(0.0, 0.0);
        c.config.linear_solver.kind = LinearSolverKind::PcgCoarse;
        let mut s: Box<Small> = Box::new(Small::new());
        build_plate(&mut s, &c).unwrap();
        // 8 ms: the impact and the start of the wetting of the whole plate.
        budget(&mut s, 0.008)
    });
    let tol = REL_TOL * w.abs() + ABS_TOL;
    println!(
        "plate 0 deg: E0 {:.4} J/m, work of the plate {w:.4} J/m, largest fluid kinetic energy {ke:.4} J/m, largest excess {worst:+.5} J/m at t = {t:.5} s (tolerance {tol:.5})",
        e0.total()
    );
    assert!(w > 0.0, "the plate did no work on the water: {w}");
    assert!(
        worst <= tol,
        "the impact created {worst} J/m (tolerance {tol})"
    );
}

#[test]
fn dam_break_creates_no_energy() {
    let (worst, t, w, e0, ke) = big_stack(|| {
        let mut c = DamBreakCase::standard();
        c.config.linear_solver.kind = LinearSolverKind::PcgCoarse;
        let mut s: Box<Small> = Box::new(Small::new());
        build_dam_break(&mut s, &c).unwrap();
        // T = t sqrt(2 g / a) = 3: the front reaches the far wall about then.
        let t_end = 3.0 / (2.0 * 9.81 / c.a()).sqrt();
        budget(&mut s, t_end)
    });
    let tol = REL_TOL * w.abs() + ABS_TOL;
    println!(
        "dam break: E0 {:.4} J/m, largest fluid kinetic energy {ke:.4} J/m, largest excess {worst:+.5} J/m at t = {t:.4} s (tolerance {tol:.5})",
        e0.total()
    );
    // The collapse turns a good part of the potential energy into motion.
    assert!(
        ke > 0.05 * e0.fluid_potential,
        "the column did not collapse: kinetic energy {ke}"
    );
    assert!(
        worst <= tol,
        "the dam break created {worst} J/m (tolerance {tol})"
    );
}
