//! Block-drop regression firmware: the core's `BlockSolver` in a static.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use mps_core::BlockSolver;
use mps_firmware::{check_all, finish, paint_stack, stack_report};
use mps_regression::BLOCK_VARIANTS;
use panic_semihosting as _;

/// The solver, in .bss: `MaybeUninit::zeroed` is all zero bits, so it takes
/// no flash (a `static` of `BlockSolver::new()` would be .data, because the
/// default configuration has non-zero fields, and so also take its size in
/// flash for the initial image).
static mut SOLVER: MaybeUninit<BlockSolver> = MaybeUninit::zeroed();

#[entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: `main` runs once and nothing else touches SOLVER, so this is
    // the only reference. All-zero bits are a valid `Solver`: its fields are
    // floats, integers, `bool`s, fieldless enums whose first variant is 0
    // (Kind::Fluid, GradientForm::Printed, LinearSolverKind::Jacobi,
    // Source::Density), an `Option` of floats, and `heapless::Vec`s of
    // length 0 - an unconfigured solver, which `build_block` resets with a
    // full configuration before any use.
    let solver: &'static mut BlockSolver = unsafe { (*(&raw mut SOLVER)).assume_init_mut() };
    let pass = check_all(solver, &BLOCK_VARIANTS);
    stack_report();
    finish(pass)
}
