//! Writes `memory.x` (from `mps2.x`) where the linker script `link.x` of
//! cortex-m-rt finds it.
//! With the `ram192k` feature the RAM region is cut to 192 KiB, the SRAM of
//! a small Cortex-M4 part, so that the `block_lean` firmware proves at link
//! time (and its run, with the stack at the top of those 192 KiB) that the
//! matrix-free block case fits.
use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    // The source is not called memory.x: the linker would find it in the
    // package directory before this generated one.
    let mut map = fs::read_to_string("mps2.x").unwrap();
    if env::var_os("CARGO_FEATURE_RAM192K").is_some() {
        map = map.replace(
            "RAM   : ORIGIN = 0x20000000, LENGTH = 4M",
            "RAM   : ORIGIN = 0x20000000, LENGTH = 192K",
        );
        assert!(map.contains("LENGTH = 192K"), "mps2.x: RAM line not found");
    }
    fs::write(out.join("memory.x"), map).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=mps2.x");
    println!("cargo:rerun-if-changed=build.rs");
}
