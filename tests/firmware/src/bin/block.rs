//! Block-drop regression firmware: the core's `BlockSolver` in a static.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use mps_core::BlockSolver;
use mps_firmware::{check_all, finish, paint_stack, stack_report};
use mps_regression::BLOCK_VARIANTS;
use panic_semihosting as _;

/// The solver, in .bss: `Solver::new()` is all zero bits, so the static
/// takes no flash (the cross-check fails if it ever lands in .data).
static mut SOLVER: BlockSolver = BlockSolver::new();

#[entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: `main` runs once and nothing else touches SOLVER, so this is
    // the only reference to it. (`build_block` resets it before use.)
    let solver: &'static mut BlockSolver = unsafe { &mut *(&raw mut SOLVER) };
    let pass = check_all(solver, &BLOCK_VARIANTS);
    stack_report();
    finish(pass)
}
