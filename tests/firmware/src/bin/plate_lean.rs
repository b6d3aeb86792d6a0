//! Matrix-free plate firmware: the core's `PlateSolverLean` (no PPE matrix)
//! in a static, checked against the golden digests of `lean-plate-2deg`.
//! Built with the `ram1m` feature (scripts/cross-check.sh), it is linked
//! into 1 MiB of RAM (an STM32H7-class part), statics and stack together.
#![no_std]
#![no_main]

use panic_semihosting as _;

mps_firmware::firmware_main!(
    mps_core::PlateSolverLean,
    mps_regression::LEAN_PLATE_VARIANTS
);
