//! The layout counts a case reports before it is built ([`Need`]) are
//! the particles its builder adds: a front end checks capacities with them.

mod common;
use common::big_stack;
use mps_core::cases::{
    build_block, build_dam_break, build_hydrostatic, build_plate, build_wedge, BlockCase, Counts,
    DamBreakCase, HydrostaticCase, Need, PlateCase, WedgeCase,
};
use mps_core::{BlockSolver, PlateSolver, Solver};

fn agree(need: Need, c: Counts) {
    assert_eq!(need.fluid, c.fluid as u64, "{need:?} {c:?}");
    assert_eq!(need.tank, (c.wall + c.dummy) as u64, "{need:?} {c:?}");
    assert_eq!(need.body, c.rigid as u64, "{need:?} {c:?}");
    assert_eq!(need.total(), c.total() as u64);
}

#[test]
fn each_case_needs_what_its_builder_adds() {
    big_stack(|| {
        let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
        for angle in [0.0, 4.0, 10.0] {
            let c = PlateCase::paper(angle);
            let built = build_plate(&mut s, &c).unwrap();
            agree(c.need(), built.counts);
            assert_eq!(c.need().total(), 11_528);
            let c = PlateCase::paper_square(angle);
            let built = build_plate(&mut s, &c).unwrap();
            agree(c.need(), built.counts);
            assert_eq!(c.need().total(), 11_532);
        }
        let c = DamBreakCase::standard();
        agree(c.need(), build_dam_break(&mut s, &c).unwrap());
        let c = HydrostaticCase::standard();
        agree(c.need(), build_hydrostatic(&mut s, &c).unwrap());
        let mut b: Box<BlockSolver> = Box::new(BlockSolver::new());
        for density in [500.0, 2000.0] {
            let c = BlockCase::paper(density);
            agree(c.need(), build_block(&mut b, &c).unwrap().counts);
            assert_eq!(c.need().total(), 3_308);
        }
    });
}

#[test]
fn the_wedge_needs_what_its_builder_adds() {
    big_stack(|| {
        // Matrix-free: only the particle count matters here.
        let mut s: Box<Solver<40_000, 0>> = Box::new(Solver::new());
        for (deg, face) in [(30.0, 58u16), (20.0, 53)] {
            let c = WedgeCase::standard(deg);
            assert_eq!(c.face_particles, face, "{deg} deg");
            let built = build_wedge(&mut s, &c).unwrap();
            agree(c.need(), built.counts);
            assert_eq!(c.need().body, 2 * face as u64 * 5);
            assert_eq!(built.gauges, 0);
            // The chine about 50 l0 from the centre line.
            let hw = c.half_width() / c.config.kernel.l0;
            assert!((hw - 50.0).abs() < 1.0, "{deg} deg: half-width {hw} l0");
        }
        assert_eq!(WedgeCase::standard(30.0).need().total(), 31_652);
        // Within the harness's largest capacity over the useful angles.
        for deg in [1.0, 10.0, 45.0, 60.0, 80.0, 88.0] {
            let n = WedgeCase::standard(deg).need().total();
            assert!(n <= 48_000, "{deg} deg: {n}");
        }
    });
}

#[test]
fn a_need_saturates_instead_of_wrapping() {
    // The square lattice's counts (a triangular pool's that large are 0,
    // which its builder rejects).
    let mut c = PlateCase::paper_square(2.0);
    c.fluid_nx = u32::MAX;
    c.fluid_ny = u32::MAX;
    c.tank.wall_layers = u32::MAX;
    let n = c.need();
    assert_eq!(n.fluid, u32::MAX as u64 * u32::MAX as u64);
    assert_eq!(n.total(), u64::MAX);
}
