//! `harness`: see the library docs and `harness --help`.

fn main() {
    std::process::exit(harness::commands::main_with_args(std::env::args_os()));
}
