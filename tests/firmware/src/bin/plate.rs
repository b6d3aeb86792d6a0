//! Plate-entry regression firmware: `PlateRegressionSolver` (the plate's
//! particle capacity with a PPE matrix budget that fits 4 MiB of RAM) in a
//! static.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use mps_firmware::{check_all, finish, paint_stack, stack_report};
use mps_regression::{PlateRegressionSolver, PLATE_VARIANTS};
use panic_semihosting as _;

/// The solver, in .bss: `Solver::new()` is all zero bits, so the static
/// takes no flash (the cross-check fails if it ever lands in .data).
static mut SOLVER: PlateRegressionSolver = PlateRegressionSolver::new();

#[entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: `main` runs once and nothing else touches SOLVER, so this is
    // the only reference to it. (`build_plate` resets it before use.)
    let solver: &'static mut PlateRegressionSolver = unsafe { &mut *(&raw mut SOLVER) };
    let pass = check_all(solver, &PLATE_VARIANTS);
    stack_report();
    finish(pass)
}
