//! Shared code of the regression firmwares (`src/bin/block.rs`,
//! `src/bin/plate.rs`, `src/bin/block_lean.rs`, each one
//! [`firmware_main!`]): runs variants through `mps_regression::check_with`,
//! prints each band's digests and a PASS/FAIL line per variant over
//! semihosting, and measures the stack the run used. The application
//! (`examples/block_app.rs`) takes only the stack measure and the exit
//! ([`paint_stack`], [`stack_used`], [`exit`]), which format nothing.
//!
//! Output lines (parsed by `scripts/cross-check.sh`):
//! - `RUN <variant> target=<target> steps=<n>`
//! - `BAND <variant> <step> flags=.. x=.. y=.. u=.. v=.. p=.. bodies=..` (hex)
//! - `PASS <variant> steps=<n> ...` or
//!   `FAIL <variant> band_end_step=<step> field=<field>` (or the solver error)
//! - `STACK used=<bytes> free=<bytes>`
//! - `RESULT PASS` / `RESULT FAIL`, then the semihosting exit status.
#![no_std]

use cortex_m_semihosting::{debug, hprintln};
use mps_core::digest::FieldDigests;
use mps_core::Solver;
use mps_regression::{check_with, Failure, Variant};

/// Name of the target the firmware was built for.
pub const TARGET: &str = if cfg!(target_abi = "eabihf") {
    "cortex-m4f"
} else {
    "cortex-m3"
};

/// Steps this target runs of `v`: the prefix `hard_float_steps` with the
/// FPU, `soft_float_steps` in soft float (see docs/cross-platform.md).
pub fn steps_for(v: &Variant) -> u32 {
    if cfg!(target_abi = "eabihf") {
        v.hard_float_steps
    } else {
        v.soft_float_steps
    }
}

fn print_band(name: &str, step: u32, d: &FieldDigests) {
    let a = d.as_array();
    let n = FieldDigests::NAMES;
    hprintln!(
        "BAND {} {} {}={:016x} {}={:016x} {}={:016x} {}={:016x} {}={:016x} {}={:016x} {}={:016x}",
        name,
        step,
        n[0],
        a[0],
        n[1],
        a[1],
        n[2],
        a[2],
        n[3],
        a[3],
        n[4],
        a[4],
        n[5],
        a[5],
        n[6],
        a[6]
    );
}

/// Checks each of `variants` in `s`; returns whether all passed.
pub fn check_all<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    variants: &[Variant],
) -> bool {
    hprintln!(
        "START target={} particles<={} matrix_entries<={}",
        TARGET,
        N,
        M
    );
    let mut all = true;
    for v in variants {
        let steps = steps_for(v);
        if steps == 0 {
            // Not run on this target (its time budget).
            hprintln!("SKIP {} target={}", v.name, TARGET);
            continue;
        }
        hprintln!("RUN {} target={} steps={}", v.name, TARGET, steps);
        match check_with(s, v, steps, |_| Ok(()), |step, d| print_band(v.name, step, d)) {
            Ok(st) => hprintln!(
                "PASS {} target={} steps={} time={} max_entries={} max_iterations={} unconverged={}",
                v.name,
                TARGET,
                st.steps,
                st.time,
                st.max_entries,
                st.max_iterations,
                st.unconverged
            ),
            Err(Failure::Mismatch(m)) => {
                all = false;
                hprintln!("FAIL {} target={} band_end_step={} field={}", m.variant, TARGET, m.band_end_step, m.field);
            }
            Err(e) => {
                all = false;
                hprintln!("FAIL {} target={} {}", v.name, TARGET, e);
            }
        }
    }
    all
}

extern "C" {
    // From cortex-m-rt's link.x: the end of .bss, and the initial stack
    // pointer (the top of RAM). The stack grows down towards .bss.
    static mut __ebss: u32;
    static mut _stack_start: u32;
}

const PAINT: u32 = 0x5aa5_c33c;
/// Stack left unpainted below the stack pointer of `paint_stack`'s caller.
const MARGIN: usize = 256;

fn bottom() -> usize {
    (&raw mut __ebss) as usize
}

/// Fills the free stack (from the end of .bss up to just below the current
/// stack pointer) with a pattern, so that [`stack_report`] can find how deep
/// the stack went.
pub fn paint_stack() {
    let sp = cortex_m::register::msp::read() as usize;
    let mut a = bottom();
    while a + 4 <= sp - MARGIN {
        // SAFETY: [end of .bss, sp - MARGIN) is RAM that nothing uses yet:
        // there is no heap, and the live stack frames are above sp.
        unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
}

/// The lowest word of the painted stack that no longer holds the pattern:
/// how deep the stack went since [`paint_stack`].
fn deepest() -> usize {
    let top = (&raw mut _stack_start) as usize;
    let mut a = bottom();
    // SAFETY: reads of the RAM painted by paint_stack, all below the stack
    // pointer, which is above the deepest use.
    while a < top && unsafe { core::ptr::read_volatile(a as *const u32) } == PAINT {
        a += 4;
    }
    a
}

/// Bytes of stack used since [`paint_stack`]: from the top of RAM down to
/// the deepest use.
pub fn stack_used() -> usize {
    (&raw mut _stack_start) as usize - deepest()
}

/// Prints the deepest stack use since [`paint_stack`] and the RAM that was
/// never reached between it and the end of .bss.
pub fn stack_report() {
    let top = (&raw mut _stack_start) as usize;
    let start = bottom();
    let a = deepest();
    hprintln!(
        "STACK used={} bytes, never reached={} bytes (stack region {} bytes)",
        top - a,
        a - start,
        top - start
    );
}

/// Exits QEMU with the pass/fail status (semihosting; no formatting, so
/// the application links it without `core::fmt`).
pub fn exit(pass: bool) -> ! {
    loop {
        debug::exit(if pass {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
    }
}

/// Prints the result line and exits QEMU with the pass/fail status.
pub fn finish(pass: bool) -> ! {
    hprintln!("RESULT {}", if pass { "PASS" } else { "FAIL" });
    exit(pass)
}

/// The whole `main` of a regression firmware: a `static` solver of type
/// `$solver` (a `Solver::new()`, all zero bits, so it lands in .bss and
/// takes no flash), checked on `$variants`, then the stack report and the
/// exit status.
#[macro_export]
macro_rules! firmware_main {
    ($solver:ty, $variants:expr) => {
        static mut SOLVER: $solver = <$solver>::new();

        #[cortex_m_rt::entry]
        fn main() -> ! {
            $crate::paint_stack();
            // SAFETY: `main` runs once and nothing else touches SOLVER, so
            // this is the only reference to it. (The case builders reset it
            // before use.)
            let solver: &'static mut $solver = unsafe { &mut *(&raw mut SOLVER) };
            let pass = $crate::check_all(solver, &$variants);
            $crate::stack_report();
            $crate::finish(pass)
        }
    };
}
