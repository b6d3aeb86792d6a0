//! Generates `src/golden.rs`: runs every regression variant on the host with
//! the core's own capacities ([`mps_core::BlockSolver`],
//! [`mps_core::PlateSolver`]) and prints the golden table as Rust source.
//!
//! Regenerate only deliberately (the core's physics changed), in a commit
//! that says why:
//!
//! ```text
//! cargo run --release -p mps-regression --example regen -- --write tests/src/golden.rs
//! ```
//!
//! Without `--write PATH` the source goes to standard output (do not redirect
//! it onto `src/golden.rs` directly: the shell would empty the file before
//! the crate is compiled). Run statistics go to standard error.
use mps_core::digest::FieldDigests;
use mps_core::{BlockSolver, BlockSolverLean, PlateSolver, PlateSolverLean, Solver};
use mps_regression::{run, Variant, BAND, LEAN_VARIANTS, PLATE_ENTRIES_PER_PARTICLE, VARIANTS};
use std::fmt::Write as _;

struct Record {
    variant: &'static Variant,
    first_band: Vec<FieldDigests>,
    bands: Vec<FieldDigests>,
    combined: u64,
    gauge_max: Vec<f32>,
    stats: mps_regression::RunStats,
    particles: usize,
}

fn record<const N: usize, const M: usize>(s: &mut Solver<N, M>, v: &'static Variant) -> Record {
    let (mut first_band, mut bands) = (Vec::new(), Vec::new());
    let stats = run(
        s,
        v,
        v.steps,
        |_| Ok(()),
        |step, d| {
            if step <= BAND {
                first_band.push(*d);
            }
            if step % BAND == 0 {
                bands.push(*d);
            }
            true
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        v.steps % BAND == 0 && stats.steps == v.steps,
        "{}: steps must be a multiple of {BAND}",
        v.name
    );
    if !v.is_block() {
        // The firmware's smaller matrix budget must hold the golden run.
        // Slots: the entries plus the two markers of every row.
        let cap = (mps_core::PLATE_PARTICLES * PLATE_ENTRIES_PER_PARTICLE) as u32;
        assert!(
            stats.max_entries + 2 * mps_core::PLATE_PARTICLES as u32 <= cap,
            "{}: {} matrix entries exceed the {cap} of PlateRegressionSolver: raise PLATE_ENTRIES_PER_PARTICLE",
            v.name,
            stats.max_entries
        );
    }
    Record {
        variant: v,
        first_band,
        bands,
        combined: s.digest(),
        gauge_max: s.gauges().iter().map(|g| g.max).collect(),
        stats,
        particles: s.len(),
    }
}

fn record_variant(v: &'static Variant) -> Record {
    // The solvers are megabytes large: build them on a thread with a big stack.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || match (v.is_block(), v.matrix_free) {
            (true, true) => record(&mut Box::new(BlockSolverLean::new()), v),
            (false, true) => record(&mut Box::new(PlateSolverLean::new()), v),
            (true, false) => record(&mut Box::new(BlockSolver::new()), v),
            (false, false) => record(&mut Box::new(PlateSolver::new()), v),
        })
        .expect("spawn")
        .join()
        .expect("variant run panicked")
}

/// The rows of the one static of all digests, `DIGESTS`, as Rust source.
#[derive(Default)]
struct Table {
    src: String,
    len: usize,
}

impl Table {
    /// Appends `variant`'s digests `list`, taken after steps `first`,
    /// `first + stride`, ... (`what`, for the comment above the run);
    /// returns where the run starts in `DIGESTS`.
    fn run(
        &mut self,
        variant: &str,
        what: &str,
        list: &[FieldDigests],
        first: u32,
        stride: u32,
    ) -> usize {
        let at = self.len;
        if at > 0 {
            self.src.push('\n');
        }
        let end = at + list.len();
        writeln!(self.src, "    // {at}..{end}: `{variant}`, after {what}").unwrap();
        for (k, b) in list.iter().enumerate() {
            let a = b.as_array();
            writeln!(
                self.src,
                "    d({:#018x}, {:#018x}, {:#018x}, {:#018x}, {:#018x}, {:#018x}, {:#018x}), // step {}",
                a[0],
                a[1],
                a[2],
                a[3],
                a[4],
                a[5],
                a[6],
                first + k as u32 * stride
            )
            .unwrap();
        }
        self.len = end;
        at
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.as_slice() {
        [] => None,
        [flag, path] if flag == "--write" => Some(path.clone()),
        _ => {
            eprintln!("usage: regen [--write PATH]");
            std::process::exit(2);
        }
    };
    // Two variants at a time (this is a two-core machine); order is kept.
    let mut records = Vec::new();
    let all: Vec<&'static Variant> = VARIANTS.iter().chain(LEAN_VARIANTS.iter()).collect();
    for pair in all.chunks(2) {
        let handles: Vec<_> = pair
            .iter()
            .map(|&v| std::thread::spawn(move || record_variant(v)))
            .collect();
        for h in handles {
            records.push(h.join().expect("variant thread"));
        }
    }

    let mut src = String::new();
    src.push_str(
        "//! Golden digests of the regression variants, generated by `examples/regen.rs`\n\
         //! with the core's own capacities (`BlockSolver`, `PlateSolver`). Do not edit by\n\
         //! hand; regenerate only deliberately, in a commit that says why:\n\
         //! `cargo run --release -p mps-regression --example regen -- --write tests/src/golden.rs`.\n\
         use super::Golden;\n\
         use mps_core::digest::FieldDigests;\n\n\
         const fn d(flags: u64, x: u64, y: u64, u: u64, v: u64, p: u64, bodies: u64) -> FieldDigests {\n    \
         FieldDigests { flags, x, y, u, v, p, bodies }\n}\n\n\
         /// The golden records, one per variant; their digests are runs of the\n\
         /// one static of all digests, `DIGESTS`.\n\
         pub static GOLDEN: &[Golden] = &[\n",
    );
    let mut table = Table::default();
    for r in &records {
        let v = r.variant;
        let st = &r.stats;
        let first_at = table.run(v.name, "each step of the first band", &r.first_band, 1, 1);
        let bands_at = table.run(v.name, "the end of each band", &r.bands, BAND, BAND);
        writeln!(
            src,
            "    // {} particles; simulated {:.6} s; max PPE matrix entries {} ({:.1} per particle); max PPE iterations {}; unconverged steps {}",
            r.particles,
            st.time,
            st.max_entries,
            st.max_entries as f64 / r.particles as f64,
            st.max_iterations,
            st.unconverged
        )
        .unwrap();
        let gm: Vec<String> = r
            .gauge_max
            .iter()
            .map(|g| format!("{:#010x}", g.to_bits()))
            .collect();
        let gv: Vec<String> = r.gauge_max.iter().map(|g| format!("{g:.3}")).collect();
        writeln!(
            src,
            "    Golden {{ variant: {:?}, steps: {}, first_band: digests({first_at}, {}), bands: digests({bands_at}, {}), combined: {:#018x}, gauge_max: &[{}] }}, // {} Pa",
            v.name,
            st.steps,
            r.first_band.len(),
            r.bands.len(),
            r.combined,
            gm.join(", "),
            gv.join(", ")
        )
        .unwrap();
        eprintln!(
            "{}: {} steps, t = {:.6} s, max entries {} ({:.2}/particle), max iterations {}, unconverged {}, gauge max {:?}",
            v.name,
            st.steps,
            st.time,
            st.max_entries,
            st.max_entries as f64 / r.particles as f64,
            st.max_iterations,
            st.unconverged,
            r.gauge_max
        );
    }
    src.push_str(
        "];\n\n\
         /// `n` digests of [`DIGESTS`] from `at`: one run of a record.\n\
         const fn digests(at: usize, n: usize) -> &'static [FieldDigests] {\n    \
         DIGESTS.split_at(at).1.split_at(n).0\n}\n\n\
         /// Every record's digests, in the order of [`GOLDEN`]: after each step\n\
         /// of its first band, then after the end of each band.\n",
    );
    writeln!(src, "static DIGESTS: [FieldDigests; {}] = [", table.len).unwrap();
    src.push_str(&table.src);
    src.push_str("];\n");

    match out {
        None => print!("{src}"),
        Some(path) => {
            let tmp = format!("{path}.tmp");
            std::fs::write(&tmp, &src).expect("write");
            std::fs::rename(&tmp, &path).expect("rename");
            eprintln!("wrote {path}");
        }
    }
}
