//! Lab: how the 0-degree plate's force impulse depends on the resolution
//! and the time step, to tell a smeared contact (a tail that scales with
//! `l0 / U`) from a physical post-impact force.
//!
//! `cargo run --release -p harness --example impulse_res -- FACTOR [COURANT_DIV] [END_S]`
//! runs the paper's plate at 0 deg with `l0 / FACTOR` and both Courant
//! numbers divided by COURANT_DIV, and prints the cumulative impulse on the
//! plate and at the centre gauge over windows in ms and in units of `l0 / U`,
//! against the linear potential-flow model with the plate sunk `U t`
//! (`harness::analysis::impulse`, interpolated between depths of whole 0.5 mm cells).
use harness::analysis::converge::{scale_plate, Variant};
use harness::analysis::impulse::{ImpulseProblem, Reference};
use harness::output::progress::Slot;
use harness::run::validation::run_plate;
use mps_core::cases::PlateCase;

fn main() {
    // The solver's arrays live on the stack of a large thread.
    std::thread::Builder::new()
        .stack_size(harness::run::job::SOLVER_STACK)
        .spawn(body)
        .expect("thread")
        .join()
        .expect("run");
}

fn body() {
    let a: Vec<String> = std::env::args().collect();
    let factor: f64 = a.get(1).map(|v| v.parse().unwrap()).unwrap_or(1.0);
    let div: f64 = a.get(2).map(|v| v.parse().unwrap()).unwrap_or(1.0);
    let end: f64 = a.get(3).map(|v| v.parse().unwrap()).unwrap_or(0.043);
    let v = Variant {
        label: "lab",
        factor,
        courant_div: div,
    };
    let case = scale_plate(&PlateCase::paper(0.0), &v);
    let slot = Slot::new("impulse_res", end);
    let run = run_plate(case, end, "impulse_res", &slot).expect("run");
    let l0 = case.config.kernel.l0 as f64;
    let u = case.velocity as f64;
    let tl = l0 / u;
    let centre = run
        .gauges
        .iter()
        .enumerate()
        .min_by(|x, y| x.1 .0.abs().total_cmp(&y.1 .0.abs()))
        .map(|g| g.0)
        .unwrap_or(0);
    println!(
        "factor {factor} div {div}: l0 {:.3} mm, l0/U {:.3} ms, contact {:.5} s, steps {}, Cp {:.1} raw {:.1}",
        l0 * 1e3,
        tl * 1e3,
        run.contact_time(),
        run.history.len() - 1,
        run.cp(),
        run.raw_cp()
    );
    // The case's tank (the same water at every resolution).
    let base = ImpulseProblem::for_plate(&case);
    let cell = 0.0005;
    let linear = |d: f64| {
        let lo = (d / cell).floor();
        let f = d / cell - lo;
        let at = |k: f64| {
            let r = Reference::new(
                ImpulseProblem {
                    sunk: k * cell,
                    ..base
                },
                60,
            );
            (r.plate_total(), r.at(base.x_c))
        };
        let (a, b) = (at(lo), at(lo + 1.0));
        (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
    };
    for w_ms in [0.25, 0.5, 0.8, 1.0, 2.0, 4.0] {
        let (g, f) = run.impulse(w_ms * 1e-3);
        let (rf, rc) = linear(u * w_ms * 1e-3);
        println!(
            "  window {w_ms:>5.2} ms: plate {f:.3} N s/m (linear {rf:.3}, {:+.1} %), centre {:.2} Pa s (linear {rc:.2}, {:+.1} %)",
            100.0 * (f - rf) / rf,
            g[centre],
            100.0 * (g[centre] - rc) / rc
        );
    }
    for w in [0.25, 0.5, 1.0, 2.0] {
        let (g, f) = run.impulse(w * tl);
        println!(
            "  window {w:>5.2} l0/U: plate {f:.3} N s/m, centre {:.2} Pa s",
            g[centre]
        );
    }
    let t0 = run.contact_time();
    for t_ms in [0.1, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0] {
        let t = t0 + t_ms * 1e-3;
        if let Some(h) = run.history.iter().find(|h| h.time >= t) {
            println!("  force at {t_ms:>4.2} ms: {:.1} N/m", h.force);
        }
    }
}
