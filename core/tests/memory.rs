//! Static memory of the solver for the paper's capacities (no heap at all:
//! the crate is `no_std` without `alloc`).
use mps_core::{
    BlockSolver, BlockSolverLean, PlateSolver, PlateSolverLean, BLOCK_PARTICLES, PLATE_PARTICLES,
};

#[test]
fn solver_sizes() {
    let b = core::mem::size_of::<BlockSolver>();
    let p = core::mem::size_of::<PlateSolver>();
    let bl = core::mem::size_of::<BlockSolverLean>();
    let pl = core::mem::size_of::<PlateSolverLean>();
    for (name, bytes, particles) in [
        (
            format!("BlockSolver ({BLOCK_PARTICLES} particles)"),
            b,
            BLOCK_PARTICLES,
        ),
        (
            format!("PlateSolver ({PLATE_PARTICLES} particles)"),
            p,
            PLATE_PARTICLES,
        ),
        ("BlockSolverLean (matrix-free)".into(), bl, BLOCK_PARTICLES),
        ("PlateSolverLean (matrix-free)".into(), pl, PLATE_PARTICLES),
    ] {
        println!(
            "{name}: {bytes} bytes, {:.1} B/particle",
            bytes as f64 / particles as f64
        );
    }
    assert!(
        bl <= 64 * BLOCK_PARTICLES,
        "matrix-free block solver above 64 B/particle"
    );
    assert!(
        pl <= 64 * PLATE_PARTICLES,
        "matrix-free plate solver above 64 B/particle"
    );
    // The block case must fit a 192 KiB-SRAM Cortex-M4 part in the
    // matrix-free mode, with 16 KiB left for the stack (the firmware's
    // deepest use is about 2.5 KiB) and the rest of the program's statics.
    assert!(
        bl + 16 * 1024 <= 192 * 1024,
        "matrix-free block solver ({bl} B) does not fit 192 KiB with a 16 KiB stack"
    );
    // State 27 B, grid 6 B, diagonal 4 B + solver vectors 16 B, matrix 6 B per slot.
    let per = 27 + 6 + 20 + 6 * mps_core::ENTRIES_PER_PARTICLE;
    assert!(
        b < BLOCK_PARTICLES * (per + 8),
        "block solver larger than its budget"
    );
    assert!(
        p < PLATE_PARTICLES * (per + 8),
        "plate solver larger than its budget"
    );
}
