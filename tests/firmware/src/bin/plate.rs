//! Plate-entry regression firmware: `PlateRegressionSolver` (the plate's
//! particle capacity with a PPE matrix budget that fits 4 MiB of RAM) in a
//! static.
#![no_std]
#![no_main]

use panic_semihosting as _;

mps_firmware::firmware_main!(
    mps_regression::PlateRegressionSolver,
    mps_regression::PLATE_VARIANTS
);
