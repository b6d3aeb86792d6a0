//! The layout counts a case reports before it is built ([`Need`]) are
//! the particles its builder adds: a front end checks capacities with them.

mod common;
use common::big_stack;
use mps_core::cases::{
    build_block, build_dam_break, build_hydrostatic, build_plate, BlockCase, Counts, DamBreakCase,
    HydrostaticCase, Need, PlateCase,
};
use mps_core::{BlockSolver, PlateSolver};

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
fn a_need_saturates_instead_of_wrapping() {
    let mut c = PlateCase::paper(2.0);
    c.fluid_nx = u32::MAX;
    c.fluid_ny = u32::MAX;
    c.tank.wall_layers = u32::MAX;
    let n = c.need();
    assert_eq!(n.fluid, u32::MAX as u64 * u32::MAX as u64);
    assert_eq!(n.total(), u64::MAX);
}
