//! Matrix-free block firmware: the core's `BlockSolverLean` (no PPE matrix)
//! in a static, checked against the golden digests of `lean-block-1000`.
//! Built with the `ram192k` feature (scripts/cross-check.sh), it is linked
//! into 192 KiB of RAM, statics and stack together.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use mps_core::BlockSolverLean;
use mps_firmware::{check_all, finish, paint_stack, stack_report};
use mps_regression::LEAN_VARIANTS;
use panic_semihosting as _;

/// The solver, in .bss (`Solver::new()` is all zero bits).
static mut SOLVER: BlockSolverLean = BlockSolverLean::new();

#[entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: `main` runs once and nothing else touches SOLVER, so this is
    // the only reference to it. (`build_block` resets it before use.)
    let solver: &'static mut BlockSolverLean = unsafe { &mut *(&raw mut SOLVER) };
    let pass = check_all(solver, &LEAN_VARIANTS);
    stack_report();
    finish(pass)
}
