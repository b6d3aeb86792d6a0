//! Matrix-free block firmware: the core's `BlockSolverLean` (no PPE matrix)
//! in a static, checked against the golden digests of `lean-block-1000`.
//! Built with the `ram192k` feature (scripts/cross-check.sh), it is linked
//! into 192 KiB of RAM, statics and stack together.
#![no_std]
#![no_main]

use panic_semihosting as _;

mps_firmware::firmware_main!(
    mps_core::BlockSolverLean,
    mps_regression::LEAN_BLOCK_VARIANTS
);
