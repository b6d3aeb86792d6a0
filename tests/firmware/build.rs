//! Writes `memory.x` (from `mps2.x`) where the linker script `link.x` of
//! cortex-m-rt finds it.
//! With the `ram192k` feature the RAM region is cut to 192 KiB, the SRAM of
//! a small Cortex-M4 part, so that the `block_lean` firmware and the
//! `block_app` example prove at link time (and their runs, with the stack at
//! the top of those 192 KiB) that the matrix-free block case fits; with
//! `ram1m` to 1 MiB (an STM32H7-class part), for `plate_lean`.
use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    // The source is not called memory.x: the linker would find it in the
    // package directory before this generated one.
    let mut map = fs::read_to_string("mps2.x").unwrap();
    let ram = match (
        env::var_os("CARGO_FEATURE_RAM192K").is_some(),
        env::var_os("CARGO_FEATURE_RAM1M").is_some(),
    ) {
        (true, true) => panic!("features ram192k and ram1m exclude each other"),
        (true, false) => Some("192K"),
        (false, true) => Some("1M"),
        (false, false) => None,
    };
    if let Some(len) = ram {
        let full = "RAM   : ORIGIN = 0x20000000, LENGTH = 4M";
        assert!(map.contains(full), "mps2.x: RAM line not found");
        map = map.replace(
            full,
            &format!("RAM   : ORIGIN = 0x20000000, LENGTH = {len}"),
        );
    }
    fs::write(out.join("memory.x"), map).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=mps2.x");
    println!("cargo:rerun-if-changed=build.rs");
}
