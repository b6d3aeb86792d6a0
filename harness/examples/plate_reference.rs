//! The plate's transducer Cp against its like-for-like reference at
//! several angles and resolutions: the table of `docs/loads-references.md`
//! (written by `scripts/loads-references.sh`).
//!
//! `cargo run --release -p harness --example plate_reference -- FACTOR END_S JOBS ANGLE...`
//! runs the paper's plate (`cases/plate.toml`'s values, `PlateCase::paper`)
//! at `l0 / FACTOR` (every count scaled as `harness converge` does) to
//! `END_S`, the angles `JOBS` at a time, and prints a Markdown table: per
//! gauge the largest transducer reading's Cp, the reference
//! (`harness::analysis::wagner_plate`) and the deviation, with the raw
//! one-particle peak and the run's steps and wall time. With `CASE_FILE=PATH`
//! in the environment the plate is read from that case file (for a variant
//! of a setting) instead of `PlateCase::paper`.
use harness::analysis::converge::{scale_plate, Variant};
use harness::analysis::wagner_plate::for_case;
use harness::output::progress::Mode;
use harness::run::pool::{run_tasks, Task};
use harness::run::validation::run_plate;
use mps_core::cases::PlateCase;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = "usage: plate_reference FACTOR END_S JOBS ANGLE...";
    let num = |i: usize| -> f64 {
        a.get(i).and_then(|v| v.parse().ok()).unwrap_or_else(|| {
            eprintln!("{usage}");
            std::process::exit(2)
        })
    };
    let (factor, end, jobs) = (num(1), num(2), num(3) as usize);
    let angles: Vec<f32> = (4..a.len()).map(|i| num(i) as f32).collect();
    if angles.is_empty() {
        eprintln!("{usage}");
        std::process::exit(2);
    }
    let v = Variant {
        label: "table",
        factor,
        courant_div: 1.0,
    };
    let file = std::env::var_os("CASE_FILE").map(|p| {
        harness::casefile::plate_file(std::path::Path::new(&p)).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(2)
        })
    });
    let base = |ang: f32| match &file {
        Some(f) => f.file.case_at(ang),
        None => PlateCase::paper(ang),
    };
    let tasks: Vec<Task<_>> = angles
        .iter()
        .map(|&ang| {
            let case = scale_plate(&base(ang), &v);
            let name = format!("plate_{ang}deg_l0/{factor}");
            let n2 = name.clone();
            Task {
                name,
                end_time: end,
                cost: 1.0,
                run: Box::new(move |s: &harness::output::progress::Slot| {
                    run_plate(case, end, &n2, s)
                }),
            }
        })
        .collect();
    let results = run_tasks(tasks, jobs.max(1), Mode::detect(true));
    let first = scale_plate(&base(angles[0]), &v);
    println!(
        "l0 = {:.3} mm, {} particles, end time {end} s\n",
        first.config.kernel.l0 * 1e3,
        first.need().total()
    );
    println!("| alpha (deg) | gauge 0 (-L): MPS / ref. / dev. | gauge 1 (centre) | gauge 2 (+L) | raw peak Cp (max) | steps | wall (s) |");
    println!("| ---: | --- | --- | --- | ---: | ---: | ---: |");
    for (ang, r) in angles.iter().zip(results) {
        let run = match r {
            Ok(run) => run,
            Err(e) => {
                println!("| {ang} | error: {e} | | | | | |");
                continue;
            }
        };
        let like = for_case(&run.case).ok();
        let mut line = format!("| {ang} |");
        for (k, cp) in run.gauge_cps().iter().enumerate() {
            match like.as_ref().and_then(|l| l.gauges[k].cp) {
                Some(rc) => line.push_str(&format!(
                    " {cp:.1} / {rc:.1} / {:+.1} % |",
                    100.0 * (cp - rc) / rc
                )),
                None => line.push_str(&format!(" {cp:.1} / n/a |")),
            }
        }
        line.push_str(&format!(
            " {:.1} | {} | {:.0} |",
            run.raw_cp(),
            run.stats.steps,
            run.stats.wall_seconds
        ));
        println!("{line}");
    }
}
