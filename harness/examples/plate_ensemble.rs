//! How much of a plate's transducer Cp is the lattice's phase: the same
//! plate started from gaps that differ by fractions of `l0` (the contact
//! meets the water's particles at another phase of the lattice; the
//! physics is the same, the contact only comes later), its readings'
//! mean, spread and range per gauge against the like-for-like reference.
//!
//! `cargo run --release -p harness --example plate_ensemble -- FACTOR END_S JOBS OFFSETS_L0 ANGLE...`
//! runs the paper's plate (or the plate of the case file `CASE_FILE=PATH`)
//! at `l0 / FACTOR` (scaled as `harness converge` does) to `END_S`, the
//! runs `JOBS` at a time, each angle once per gap offset of the
//! comma-separated `OFFSETS_L0` (in `l0`, added to the case's gap), and
//! prints a Markdown table; with `MEMBERS_CSV=PATH` every run's readings
//! are written there too.
use harness::analysis::converge::{scale_plate, Variant};
use harness::analysis::wagner_plate::for_case;
use harness::output::progress::Mode;
use harness::run::pool::{run_tasks, Task};
use harness::run::validation::run_plate;
use mps_core::cases::PlateCase;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = "usage: plate_ensemble FACTOR END_S JOBS OFFSETS_L0 ANGLE...";
    let fail = || -> ! {
        eprintln!("{usage}");
        std::process::exit(2)
    };
    let num = |i: usize| -> f64 {
        a.get(i)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| fail())
    };
    let (factor, end, jobs) = (num(1), num(2), num(3) as usize);
    let offsets: Vec<f32> = a
        .get(4)
        .unwrap_or_else(|| fail())
        .split(',')
        .map(|s| s.trim().parse().unwrap_or_else(|_| fail()))
        .collect();
    let angles: Vec<f32> = (5..a.len()).map(|i| num(i) as f32).collect();
    if angles.is_empty() || offsets.is_empty() {
        fail();
    }
    let file = std::env::var_os("CASE_FILE").map(|p| {
        harness::casefile::plate_file(std::path::Path::new(&p)).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(2)
        })
    });
    let v = Variant {
        label: "ensemble",
        factor,
        courant_div: 1.0,
    };
    let base = |ang: f32, off: f32| {
        let mut c = match &file {
            Some(f) => f.file.case_at(ang),
            None => PlateCase::paper(ang),
        };
        c.gap += off * c.config.kernel.l0;
        scale_plate(&c, &v)
    };
    let mut tasks = Vec::new();
    for &ang in &angles {
        for &off in &offsets {
            let case = base(ang, off);
            let name = format!("plate_{ang}deg_gap+{off}l0");
            let n2 = name.clone();
            tasks.push(Task {
                name,
                end_time: end,
                cost: 1.0,
                run: Box::new(move |s: &harness::output::progress::Slot| {
                    run_plate(case, end, &n2, s)
                }),
            });
        }
    }
    let results = run_tasks(tasks, jobs.max(1), Mode::detect(true));
    let first = base(angles[0], 0.0);
    println!(
        "l0 = {:.3} mm, {} particles, end time {end} s, gap offsets {:?} l0\n",
        first.config.kernel.l0 * 1e3,
        first.need().total(),
        offsets
    );
    println!("| alpha (deg) | gauge | runs | mean Cp | sd | min - max | reference | mean's deviation | range's deviation |");
    println!("| ---: | --- | ---: | ---: | ---: | --- | ---: | ---: | --- |");
    let mut csv = String::from("alpha_deg,gap_offset_l0,gauge,cp,raw_peak_cp,steps\n");
    let mut it = results.into_iter();
    for &ang in &angles {
        let mut cps: Vec<Vec<f64>> = vec![Vec::new(); 3];
        let mut like = None;
        for &off in &offsets {
            match it.next() {
                Some(Ok(run)) => {
                    if like.is_none() {
                        like = for_case(&run.case).ok();
                    }
                    for (k, cp) in run.gauge_cps().iter().enumerate().take(3) {
                        cps[k].push(*cp);
                        csv.push_str(&format!(
                            "{ang},{off},{k},{cp:.3},{:.3},{}\n",
                            run.raw_cp(),
                            run.stats.steps
                        ));
                    }
                }
                Some(Err(e)) => eprintln!("{ang} deg, offset {off}: {e}"),
                None => {}
            }
        }
        for (k, name) in ["0 (-L)", "1 (centre)", "2 (+L)"].iter().enumerate() {
            let xs = &cps[k];
            if xs.is_empty() {
                continue;
            }
            let n = xs.len() as f64;
            let mean = xs.iter().sum::<f64>() / n;
            let sd = if xs.len() > 1 {
                (xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0)).sqrt()
            } else {
                0.0
            };
            let lo = xs.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let rc = like.as_ref().and_then(|l| l.gauges[k].cp);
            let (r, d, dr) = match rc {
                Some(rc) => (
                    format!("{rc:.1}"),
                    format!("{:+.1} %", 100.0 * (mean - rc) / rc),
                    format!(
                        "{:+.1} to {:+.1} %",
                        100.0 * (lo - rc) / rc,
                        100.0 * (hi - rc) / rc
                    ),
                ),
                None => ("n/a".into(), "n/a".into(), "n/a".into()),
            };
            println!(
                "| {ang} | {name} | {} | {mean:.1} | {sd:.1} | {lo:.1} - {hi:.1} | {r} | {d} | {dr} |",
                xs.len()
            );
        }
    }
    if let Some(p) = std::env::var_os("MEMBERS_CSV") {
        if let Err(e) = std::fs::write(&p, csv) {
            eprintln!("{}: {e}", std::path::Path::new(&p).display());
            std::process::exit(1);
        }
    }
}
