//! Block-drop regression firmware: the core's `BlockSolver` in a static.
#![no_std]
#![no_main]

use panic_semihosting as _;

mps_firmware::firmware_main!(mps_core::BlockSolver, mps_regression::BLOCK_VARIANTS);
