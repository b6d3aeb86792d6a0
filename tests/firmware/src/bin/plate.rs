//! Plate-entry regression firmware: `PlateRegressionSolver` (the plate's
//! particle capacity with a PPE matrix budget that fits 4 MiB of RAM) in a
//! static.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use mps_firmware::{check_all, finish, paint_stack, stack_report};
use mps_regression::{PlateRegressionSolver, PLATE_VARIANTS};
use panic_semihosting as _;

/// The solver, in .bss (see `block.rs` for why `MaybeUninit::zeroed`).
static mut SOLVER: MaybeUninit<PlateRegressionSolver> = MaybeUninit::zeroed();

#[entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: as in `block.rs`: the only reference, and all-zero bits are a
    // valid (unconfigured) `Solver`, which `build_plate` resets before use.
    let solver: &'static mut PlateRegressionSolver = unsafe { (*(&raw mut SOLVER)).assume_init_mut() };
    let pass = check_all(solver, &PLATE_VARIANTS);
    stack_report();
    finish(pass)
}
