//! The golden digests on the host: every variant matches band by band (in
//! the unoptimised `cargo test` build and the release build alike), and a
//! one-ulp change of the input is caught and reported with its band and
//! field.
use mps_core::digest::FieldDigests;
use mps_core::{BlockSolver, BlockSolverLean, Kind, PlateSolverLean, Solver};
use mps_regression::{
    check, check_with, compare_band, first_difference, golden_at, golden_of, is_checkpoint, run,
    variant, Failure, Mismatch, PlateRegressionSolver, Variant, BAND, LEAN_VARIANTS, VARIANTS,
};

/// Runs `f` on a thread with a stack big enough to build a solver (the
/// unoptimised build constructs it on the stack before boxing it).
fn big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap()
}

fn check_variant(name: &'static str) {
    let v = *variant(name).unwrap();
    let r = big_stack(move || {
        if v.matrix_free && v.is_block() {
            check(&mut Box::new(BlockSolverLean::new()), &v, v.steps)
        } else if v.matrix_free {
            check(&mut Box::new(PlateSolverLean::new()), &v, v.steps)
        } else if v.is_block() {
            check(&mut Box::new(BlockSolver::new()), &v, v.steps)
        } else {
            check(&mut Box::new(PlateRegressionSolver::new()), &v, v.steps)
        }
    });
    match r {
        Ok(stats) => assert_eq!(stats.steps, v.steps),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn block_500_matches_golden() {
    check_variant("block-500");
}

#[test]
fn block_1000_matches_golden() {
    check_variant("block-1000");
}

#[test]
fn block_2000_matches_golden() {
    check_variant("block-2000");
}

#[test]
fn plate_0deg_matches_golden() {
    check_variant("plate-0deg");
}

#[test]
fn plate_2deg_matches_golden() {
    check_variant("plate-2deg");
}

#[test]
fn plate_8deg_matches_golden() {
    check_variant("plate-8deg");
}

#[test]
fn lean_block_1000_matches_golden() {
    check_variant("lean-block-1000");
}

#[test]
fn lean_plate_2deg_matches_golden() {
    check_variant("lean-plate-2deg");
}

#[test]
fn golden_table_covers_every_variant() {
    for v in VARIANTS.iter().chain(LEAN_VARIANTS.iter()) {
        let g = golden_of(v.name).unwrap_or_else(|| panic!("{}: no golden record", v.name));
        assert_eq!(g.steps, v.steps, "{}", v.name);
        assert_eq!(g.bands.len() as u32, v.steps / BAND, "{}", v.name);
        assert_eq!(g.first_band.len() as u32, BAND, "{}", v.name);
        assert_eq!(
            g.first_band.last(),
            g.bands.first(),
            "{}: step {BAND} is in both lists",
            v.name
        );
        assert!(v.steps % BAND == 0, "{}", v.name);
        // The emulated prefixes end on checkpoints of the golden run; the
        // Cortex-M4F runs every variant, the Cortex-M3 (soft float, 0 = not
        // run) at least one block and the flat plate.
        for n in [v.hard_float_steps, v.soft_float_steps] {
            assert!(n == 0 || (is_checkpoint(n) && n <= v.steps), "{}", v.name);
        }
        assert!(v.hard_float_steps > 0, "{}", v.name);
        // The final combined digest is the last band's.
        assert_eq!(g.bands.last().unwrap().combined(), g.combined, "{}", v.name);
        // Consecutive checkpoints differ: the state moves every step.
        let all: Vec<_> = (1..=v.steps).filter_map(|k| golden_at(g, k)).collect();
        assert_eq!(all.len() as u32, BAND + v.steps / BAND - 1, "{}", v.name);
        assert!(
            all.windows(2).all(|w| w[0].combined() != w[1].combined()),
            "{}",
            v.name
        );
        if v.is_block() {
            assert!(
                v.matrix_free || v.steps >= 100,
                "{}: the block runs at least 100 steps",
                v.name
            );
            assert_eq!(g.gauge_max.len(), 1, "{}", v.name);
        } else {
            assert_eq!(g.gauge_max.len(), 3, "{}", v.name);
        }
        // Every variant is past the impact by its last step: a gauge on the
        // body has read a pressure.
        assert!(
            g.gauge_max.iter().any(|b| f32::from_bits(*b) > 0.0),
            "{}: no impact in the golden run",
            v.name
        );
    }
    let mut names: Vec<_> = VARIANTS
        .iter()
        .chain(LEAN_VARIANTS.iter())
        .map(|v| v.name)
        .collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), VARIANTS.len() + LEAN_VARIANTS.len());
}

/// A fluid particle in the middle of the top row of the block's water.
fn surface_particle<const N: usize, const M: usize>(s: &Solver<N, M>) -> usize {
    let i = 49 * 50 + 25;
    assert_eq!(s.kind(i), Some(Kind::Fluid));
    i
}

fn one_ulp_up(x: f32) -> f32 {
    assert!(x > 0.0);
    f32::from_bits(x.to_bits() + 1)
}

/// Whether the golden run of `name` has a gauge pressure above zero by `step`.
fn loaded_by(name: &str, step: u32) -> bool {
    let v = *variant(name).unwrap();
    big_stack(move || {
        let mut loaded = false;
        let mut go = |s: &mut dyn FnMut() -> Vec<f32>| loaded |= s().iter().any(|g| *g > 0.0);
        if v.is_block() {
            let mut s = Box::new(BlockSolver::new());
            run(&mut *s, &v, step, |_| Ok(()), |_, _| true).unwrap();
            go(&mut || s.gauges().iter().map(|g| g.max).collect());
        } else {
            let mut s = Box::new(PlateRegressionSolver::new());
            run(&mut *s, &v, step, |_| Ok(()), |_, _| true).unwrap();
            go(&mut || s.gauges().iter().map(|g| g.max).collect());
        }
        loaded
    })
}

#[test]
fn the_soft_float_prefix_of_block_and_flat_plate_is_past_the_impact() {
    // The Cortex-M3 runs `soft_float_steps` of each variant: the block has
    // loaded the water by then, and the flat plate's gauges read its impact.
    // (The inclined plates are not run in soft float.)
    for name in ["block-500", "block-1000", "block-2000", "plate-0deg"] {
        let v = variant(name).unwrap();
        assert!(
            loaded_by(name, v.soft_float_steps),
            "{name}: no gauge pressure in the first {} steps",
            v.soft_float_steps
        );
    }
}

#[test]
fn one_ulp_perturbation_changes_the_digest_and_is_reported() {
    let v: Variant = *variant("block-1000").unwrap();
    let g = golden_of(v.name).unwrap();
    let (result, digests, initial) = big_stack(move || {
        let mut s = Box::new(BlockSolver::new());
        let mut initial = (0u64, 0u64);
        let mut digests: Vec<FieldDigests> = Vec::new();
        // The unperturbed initial state, for comparison.
        mps_regression::build(&mut *s, &v).unwrap();
        initial.0 = s.digest();
        // The same state with one particle moved by one ulp.
        let result = check_with(
            &mut *s,
            &v,
            2 * BAND,
            |s| {
                let i = surface_particle(s);
                let (x, y) = (s.particles().x[i], s.particles().y[i]);
                s.set_position(i, one_ulp_up(x), y)?;
                initial.1 = s.digest();
                Ok(())
            },
            |_, d| digests.push(*d),
        );
        (result, digests, initial)
    });
    assert_ne!(
        initial.0, initial.1,
        "a one-ulp move must change the initial digest"
    );
    // The check stops at the first checkpoint (step 1), which differs from
    // the golden one.
    assert_eq!(digests.len(), 1);
    assert_ne!(digests[0], g.first_band[0]);
    assert_ne!(digests[0].combined(), g.first_band[0].combined());
    let field = first_difference(&g.first_band[0], &digests[0]).unwrap();
    // Moving a fluid particle along x shows first in the positions.
    assert_eq!(field, "x");
    assert_eq!(
        result,
        Err(Failure::Mismatch(Mismatch {
            variant: "block-1000",
            band_end_step: 1,
            field
        }))
    );
    let text = format!("{}", result.unwrap_err());
    assert!(
        text.contains("block-1000") && text.contains("step 1 ") && text.contains("`x`"),
        "{text}"
    );
}

#[test]
fn unperturbed_run_reproduces_its_first_bands() {
    // The control of the test above: the same run without the move matches.
    let v: Variant = *variant("block-1000").unwrap();
    let g = golden_of(v.name).unwrap();
    let bands = big_stack(move || {
        let mut bands = Vec::new();
        run(
            &mut Box::new(BlockSolver::new()),
            &v,
            2 * BAND,
            |_| Ok(()),
            |_, d| {
                bands.push(*d);
                true
            },
        )
        .unwrap();
        bands
    });
    assert_eq!(&bands[..BAND as usize], g.first_band);
    assert_eq!(bands[BAND as usize..], [g.bands[1]]); // step 2 BAND (step BAND is the first band's last)
}

#[test]
fn compare_band_names_the_band_and_first_differing_field() {
    let g = golden_of("block-1000").unwrap();
    let band = 2; // steps 21..=30
    let step = (band as u32 + 1) * BAND;
    let want = g.bands[band];
    assert_eq!(compare_band(g, step, &want), Ok(()));
    for (k, name) in FieldDigests::NAMES.iter().enumerate() {
        // Change field k and every field after it: the report names field k.
        let mut a = want.as_array();
        for d in a.iter_mut().skip(k) {
            *d ^= 1;
        }
        let got = FieldDigests {
            flags: a[0],
            x: a[1],
            y: a[2],
            u: a[3],
            v: a[4],
            p: a[5],
            bodies: a[6],
        };
        assert_eq!(
            compare_band(g, step, &got),
            Err(Mismatch {
                variant: "block-1000",
                band_end_step: step,
                field: name
            }),
            "field {name}"
        );
    }
    // Inside the first band every step is a checkpoint.
    assert_eq!(compare_band(g, 3, &g.first_band[2]), Ok(()));
    assert_eq!(
        compare_band(g, 3, &g.first_band[3])
            .unwrap_err()
            .band_end_step,
        3
    );
    // A step that is no checkpoint, or past the golden run, is reported too.
    assert!(compare_band(g, step + 1, &want).is_err());
    assert!(compare_band(g, g.steps + BAND, &want).is_err());
    assert!(compare_band(g, 0, &want).is_err());
}

#[test]
fn check_refuses_steps_without_golden_bands() {
    let v: Variant = *variant("block-500").unwrap();
    let r = big_stack(move || {
        let mut s = Box::new(BlockSolver::new());
        [
            check(&mut s, &v, v.steps + BAND),
            check(&mut s, &v, BAND + 1),
            check(&mut s, &v, 0),
        ]
    });
    for e in r {
        assert!(
            matches!(
                e,
                Err(Failure::NoGolden {
                    variant: "block-500",
                    ..
                })
            ),
            "{e:?}"
        );
    }
}
