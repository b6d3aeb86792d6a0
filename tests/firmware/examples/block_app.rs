//! The smallest application of the solver: what a user pays in flash and RAM
//! to link it (see docs/footprint.md).
//!
//! Builds the block drop (section 4.1, 1000 kg/m^3, the block resting on the
//! water as in the regression's `lean-block-1000`) in the matrix-free solver
//! [`mps_core::BlockSolverLean`], takes [`STEPS`] steps, reads the gauge at the
//! block's bottom centre, and reports one line over semihosting at the end:
//!
//! `APP steps=<n> time=<f32 hex> gauge=<f32 hex> max=<f32 hex> digest=<u64 hex> stack=<bytes>`
//!
//! (or `APP error <kind> step=<n>`), then exits QEMU with the status.
//! Nothing is formatted on the hot path and `core::fmt` is not linked: the
//! numbers are written as hex by hand. A panic (there should be none: the
//! core's API returns errors) exits with the failure status, like
//! `panic-halt` but without hanging the emulator.
//!
//! Built by `scripts/cross-check.sh` with the firmware package's `app`
//! profile (`opt-level = "s"`, fat LTO, one codegen unit, `panic = "abort"`)
//! and the `ram192k` memory map, so the link itself proves that statics and
//! stack fit 192 KiB; the host recomputes the same steps and compares every
//! number bit for bit (`tests/examples/check_logs.rs`).
#![no_std]
#![no_main]

use cortex_m_semihosting::hio;
use mps_core::cases::{build_block, BlockCase};
use mps_core::{BlockSolverLean, Error, LinearSolverKind};
use mps_firmware::{exit, paint_stack, stack_used};

/// Steps the application takes (5 ms of simulated time at dt = 1 ms; the
/// host check, `tests/examples/check_logs.rs`, expects as many).
pub const STEPS: u32 = 5;

/// The solver: all zero bits, so it is in .bss and takes no flash.
static mut SOLVER: BlockSolverLean = BlockSolverLean::new();

#[cortex_m_rt::entry]
fn main() -> ! {
    paint_stack();
    // SAFETY: `main` runs once and is the only user of SOLVER.
    let s: &'static mut BlockSolverLean = unsafe { &mut *(&raw mut SOLVER) };
    let mut out = Line::new();
    let ok = match run(s) {
        Ok(()) => {
            let g = &s.gauges()[0];
            out.word(b"APP steps=");
            out.dec(s.steps());
            out.word(b" time=");
            out.hex(s.time().to_bits() as u64, 8);
            out.word(b" gauge=");
            out.hex(g.value.to_bits() as u64, 8);
            out.word(b" max=");
            out.hex(g.max.to_bits() as u64, 8);
            out.word(b" digest=");
            out.hex(s.digest(), 16);
            true
        }
        Err(e) => {
            out.word(b"APP error ");
            out.word(kind(&e));
            out.word(b" step=");
            out.dec(s.steps() + 1);
            false
        }
    };
    out.word(b" stack=");
    out.dec(stack_used() as u32);
    out.word(b"\n");
    if let Ok(mut h) = hio::hstdout() {
        let _ = h.write_all(out.bytes());
    }
    exit(ok)
}

/// The application: build the case, step it.
fn run(s: &mut BlockSolverLean) -> Result<(), Error> {
    let mut case = BlockCase::paper(1000.0);
    // The regression's block: resting on the water (no free fall), and the
    // diagonal preconditioner (the two-level one needs the matrix slots that
    // the matrix-free solver does not have).
    case.gap = 0.0;
    case.config.linear_solver.kind = LinearSolverKind::Pcg;
    build_block(s, &case)?;
    for _ in 0..STEPS {
        s.step()?;
    }
    Ok(())
}

/// A short name of the error's kind (no `core::fmt`).
fn kind(e: &Error) -> &'static [u8] {
    match e {
        Error::CapacityExceeded { .. } => b"capacity",
        Error::InvalidParameter { .. } => b"parameter",
        Error::NonFinite { .. } => b"non-finite",
        Error::SolverNotConverged { .. } => b"not-converged",
        Error::OutOfDomain { .. } => b"out-of-domain",
        Error::UnknownBody { .. } => b"body",
        Error::NotConfigured => b"not-configured",
        Error::Stalled { .. } => b"stalled",
        #[allow(unreachable_patterns)]
        _ => b"other",
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    exit(false)
}

/// The report line, in a fixed buffer.
struct Line {
    buf: [u8; 160],
    len: usize,
}

impl Line {
    const fn new() -> Line {
        Line {
            buf: [0; 160],
            len: 0,
        }
    }
    fn push(&mut self, b: u8) {
        if self.len < self.buf.len() {
            self.buf[self.len] = b;
            self.len += 1;
        }
    }
    fn word(&mut self, w: &[u8]) {
        for &b in w {
            self.push(b);
        }
    }
    /// `digits` hex digits of `v`, most significant first.
    fn hex(&mut self, v: u64, digits: u32) {
        for k in (0..digits).rev() {
            let d = ((v >> (4 * k)) & 0xf) as u8;
            self.push(if d < 10 { b'0' + d } else { b'a' + d - 10 });
        }
    }
    fn dec(&mut self, v: u32) {
        let mut d = [0u8; 10];
        let (mut n, mut v) = (0, v);
        loop {
            d[n] = b'0' + (v % 10) as u8;
            n += 1;
            v /= 10;
            if v == 0 {
                break;
            }
        }
        while n > 0 {
            n -= 1;
            self.push(d[n]);
        }
    }
    fn bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}
