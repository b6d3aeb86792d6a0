//! Checks the cross-target logs against the golden table, independently of
//! the firmware's own verdict: every digest a firmware printed must be the
//! golden one, every checkpoint of the steps it was to run must be there,
//! and each variant must have passed. It also recomputes the minimal
//! application (`tests/firmware/examples/block_app.rs`) on the host and
//! compares its report bit for bit. Used by `scripts/cross-check.sh`.
//!
//! `cargo run --release -p mps-regression --example check_logs -- LOG_DIR`
//! reads `LOG_DIR/{m4-block,m4-plate,m4-lean,m4-plate-lean,m3-block,m3-plate,m4-app}.log`;
//! exit 0 when every variant and the application check, 1 otherwise.
use mps_core::digest::FieldDigests;
use mps_core::BlockSolverLean;
use mps_regression::{
    block_case, golden_at, golden_of, is_checkpoint, Variant, LEAN_VARIANTS, VARIANTS,
};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The firmware jobs: log name, target, the prefix of their variants' names.
const JOBS: [(&str, &str, &str); 6] = [
    ("m4-block", "cortex-m4f", "block"),
    ("m4-plate", "cortex-m4f", "plate"),
    ("m4-lean", "cortex-m4f", "lean-block"),
    ("m4-plate-lean", "cortex-m4f", "lean-plate"),
    ("m3-block", "cortex-m3", "block"),
    ("m3-plate", "cortex-m3", "plate"),
];

/// What a firmware log says: the digests of its `BAND` lines by variant and
/// step, and the variants of its `PASS` lines.
type Log = (BTreeMap<(String, u32), [u64; 7]>, BTreeSet<String>);

/// `BAND <variant> <step> flags=.. x=.. ...` lines and `PASS <variant>` lines.
fn read_log(text: &str) -> Log {
    let (mut got, mut passed) = (BTreeMap::new(), BTreeSet::new());
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.first() {
            Some(&"BAND") if f.len() == 10 => {
                let (Ok(step), Some(vals)) = (
                    f[2].parse::<u32>(),
                    f[3..]
                        .iter()
                        .map(|kv| {
                            kv.split_once('=')
                                .and_then(|(_, v)| u64::from_str_radix(v, 16).ok())
                        })
                        .collect::<Option<Vec<u64>>>(),
                ) else {
                    continue;
                };
                let mut a = [0u64; 7];
                a.copy_from_slice(&vals);
                got.insert((f[1].to_string(), step), a);
            }
            Some(&"PASS") if f.len() > 1 => {
                passed.insert(f[1].to_string());
            }
            _ => {}
        }
    }
    (got, passed)
}

/// Steps the application takes (`STEPS` in `tests/firmware/examples/block_app.rs`).
const APP_STEPS: u32 = 5;

/// The `APP steps=.. time=.. gauge=.. max=.. digest=.. stack=..` line: the
/// values of its `key=hex` fields (steps and stack in decimal).
fn read_app(text: &str) -> Option<BTreeMap<String, u64>> {
    let line = text.lines().find(|l| l.starts_with("APP "))?;
    let mut m = BTreeMap::new();
    for kv in line.split_whitespace().skip(1) {
        let (k, v) = kv.split_once('=')?;
        let radix = if k == "steps" || k == "stack" { 10 } else { 16 };
        m.insert(k.to_string(), u64::from_str_radix(v, radix).ok()?);
    }
    Some(m)
}

/// The application's run on the host: the same case and steps as the
/// firmware, in the same matrix-free solver; what it reports.
fn app_on_host(steps: u32) -> BTreeMap<String, u64> {
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut s = Box::new(BlockSolverLean::new());
            mps_core::cases::build_block(
                &mut *s,
                &block_case(1000.0, mps_core::cases::Packing::Triangular),
            )
            .expect("build");
            for _ in 0..steps {
                s.step().expect("step");
            }
            let g = s.gauges()[0];
            BTreeMap::from([
                ("steps".to_string(), u64::from(s.steps())),
                ("time".to_string(), u64::from(s.time().to_bits())),
                ("gauge".to_string(), u64::from(g.value.to_bits())),
                ("max".to_string(), u64::from(g.max.to_bits())),
                ("digest".to_string(), s.digest()),
            ])
        })
        .expect("spawn")
        .join()
        .expect("host run")
}

/// Checks the application's log against the host's run; whether it holds.
fn check_app(dir: &str) -> bool {
    let text = std::fs::read(Path::new(dir).join("m4-app.log"))
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    let Some(got) = read_app(&text) else {
        println!("FAIL block_app cortex-m4f: no APP report line");
        return false;
    };
    if got.get("steps") != Some(&u64::from(APP_STEPS)) {
        println!(
            "FAIL block_app cortex-m4f: ran {:?} steps, not {APP_STEPS}",
            got.get("steps")
        );
        return false;
    }
    let want = app_on_host(APP_STEPS);
    for (k, w) in &want {
        if got.get(k) != Some(w) {
            println!(
                "FAIL block_app cortex-m4f: {k} = {:x?}, the host has {w:x}",
                got.get(k)
            );
            return false;
        }
    }
    println!(
        "ok   block_app   cortex-m4f steps 1..{APP_STEPS}: gauge {:.3} Pa (max {:.3} Pa), time and state digest identical to the host's; stack {} B",
        f32::from_bits(want["gauge"] as u32),
        f32::from_bits(want["max"] as u32),
        got.get("stack").copied().unwrap_or(0)
    );
    true
}

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| {
        eprintln!("usage: check_logs LOG_DIR");
        std::process::exit(2)
    });
    let variants: Vec<&Variant> = VARIANTS.iter().chain(LEAN_VARIANTS.iter()).collect();
    let mut bad = false;
    for (job, target, kind) in JOBS {
        if !variants.iter().any(|v| v.name.starts_with(kind)) {
            println!("FAIL checker: no {kind} variant for {job}");
            bad = true;
        }
        let text = std::fs::read(Path::new(&dir).join(format!("{job}.log")))
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .unwrap_or_default();
        let (got, passed) = read_log(&text);
        for v in variants.iter().filter(|v| v.name.starts_with(kind)) {
            let n = if target == "cortex-m4f" {
                v.hard_float_steps
            } else {
                v.soft_float_steps
            };
            if n == 0 {
                println!("skip {:11} {target:10} (not run on this target)", v.name);
                continue;
            }
            let Some(g) = golden_of(v.name) else {
                println!("FAIL {} {target}: no golden record", v.name);
                bad = true;
                continue;
            };
            let expect: Vec<u32> = (1..=n).filter(|&k| is_checkpoint(k)).collect();
            let mut ok = true;
            for &k in &expect {
                let Some(want) = golden_at(g, k) else {
                    println!("FAIL {} {target}: no golden digests for step {k}", v.name);
                    ok = false;
                    break;
                };
                let Some(have) = got.get(&(v.name.to_string(), k)) else {
                    println!("FAIL {} {target}: no digests printed for step {k}", v.name);
                    ok = false;
                    break;
                };
                let w = want.as_array();
                if let Some(i) = (0..7).find(|&i| w[i] != have[i]) {
                    println!(
                        "FAIL {} {target} band_end_step={k} field={}",
                        v.name,
                        FieldDigests::NAMES[i]
                    );
                    ok = false;
                    break;
                }
            }
            if ok && !passed.contains(v.name) {
                println!("FAIL {} {target}: no PASS line", v.name);
                ok = false;
            }
            if ok {
                println!(
                    "ok   {:11} {target:10} steps 1..{n}: {} checkpoints identical to the golden table",
                    v.name,
                    expect.len()
                );
            }
            bad |= !ok;
        }
    }
    bad |= !check_app(&dir);
    std::process::exit(i32::from(bad));
}
