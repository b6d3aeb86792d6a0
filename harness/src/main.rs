fn main() {
    eprintln!("harness: not built yet");
    std::process::exit(2);
}
