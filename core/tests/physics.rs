//! Physics checks: hydrostatic pressure (the canonical MPS test), a neutral
//! body in still water, and the paper's free-body outcomes.
mod common;
use common::{big_stack, fill_still_tank, still_config};
use mps_core::cases::{add_triangular_pool, build_block, BlockCase, TriangularPool};
use mps_core::{Config, Kind, LinearSolverKind, Solver};

type Small = Solver<1400, { 1400 * mps_core::ENTRIES_PER_PARTICLE }>;

/// 20 x 20 water (l0 = 1 cm) in a tank of 3 wall layers, optionally with a
/// 4 x 4 body of `density` centred at mid-depth in place of fluid particles.
///
/// The default scheme at the paper's radii (2.1 / 4.0 l0), no viscosity.
fn still_tank<const N: usize, const M: usize>(s: &mut Solver<N, M>, body: Option<f32>) -> Config {
    still_tank_with(s, body, LinearSolverKind::PcgCoarse)
}

/// [`still_tank`] with the PPE solved by `solver`.
fn still_tank_with<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    body: Option<f32>,
    solver: LinearSolverKind,
) -> Config {
    let cfg = still_config(solver, 0.245);
    fill_still_tank(s, cfg, body);
    cfg
}

/// Still water on a triangular lattice (`TriangularPool`: 20/19 particles
/// in alternate rows, 21 rows, about 19 `l0` deep), the default scheme with
/// the two-level solver, in the 3-layer tank of the same lattice.
fn still_pool<const N: usize, const M: usize>(s: &mut Solver<N, M>) -> (Config, f32) {
    let cfg = still_config(LinearSolverKind::PcgCoarse, 0.27);
    s.reset(cfg).unwrap();
    let pool = TriangularPool {
        columns: 20,
        rows: 21,
        wall_layers: 3,
        side_rows: 32,
    };
    add_triangular_pool(s, &pool).unwrap();
    (cfg, pool.head(cfg.kernel.l0))
}

fn hydrostatic<const N: usize, const M: usize>(label: &'static str) {
    // Paper radii, no viscosity, the default scheme (see `still_pool`).
    let (p_mean, p_ref, v_late, v_all, rms_late, sqrt_gh) = big_stack(|| {
        let mut s: Box<Solver<N, M>> = Box::new(Solver::new());
        // Depth of the bottom row: the surface is half a row above the top
        // row.
        let (cfg, h) = still_pool(&mut s);
        let g = -cfg.physics.gy;
        let (mut sum, mut cnt) = (0.0f64, 0u32);
        let (mut v_late, mut v_all, mut rms_late) = (0.0f32, 0.0f32, 0.0f32);
        while s.time() < 3.0 {
            let r = s.step().unwrap();
            let p = s.particles();
            let (mut vmax, mut v2, mut nf) = (0.0f32, 0.0f64, 0u32);
            for i in 0..s.len() {
                if p.kind[i] == Kind::Fluid {
                    let q = p.u[i] * p.u[i] + p.v[i] * p.v[i];
                    vmax = vmax.max(q.sqrt());
                    v2 += q as f64;
                    nf += 1;
                }
            }
            v_all = v_all.max(vmax);
            if r.time > 1.0 {
                v_late = v_late.max(vmax);
                rms_late = rms_late.max((v2 / nf as f64).sqrt() as f32);
            }
            if r.time > 2.0 {
                for i in 0..s.len() {
                    if p.kind[i] == Kind::Fluid && p.y[i] < 0.5 * cfg.kernel.l0 {
                        sum += p.p[i] as f64;
                        cnt += 1;
                    }
                }
            }
        }
        (
            (sum / cnt as f64) as f32,
            cfg.physics.rho * g * h,
            v_late,
            v_all,
            rms_late,
            (g * h).sqrt(),
        )
    });
    let err = (p_mean - p_ref) / p_ref;
    println!("hydrostatic ({label}): mean bottom-row pressure over 2-3 s {p_mean:.1} Pa, rho g h {p_ref:.1} Pa, error {:+.2} %", 100.0 * err);
    println!(
        "hydrostatic ({label}): after 1 s, largest rms speed {:.2} % and largest speed {:.2} % of sqrt(gh); largest speed over the whole run {:.2} %",
        100.0 * rms_late / sqrt_gh,
        100.0 * v_late / sqrt_gh,
        100.0 * v_all / sqrt_gh
    );
    assert!(
        err.abs() < 0.02,
        "bottom pressure off by {:.2} %",
        100.0 * err
    );
    assert!(rms_late < 0.02 * sqrt_gh, "rms speed {rms_late} m/s");
    // Issue 9: no particle faster than 10 % of sqrt(gh) over the 3 s. (From
    // the square lattice the start reaches 14 %: it rearranges once.)
    assert!(v_all < 0.10 * sqrt_gh, "still water moves at {v_all} m/s");
    assert!(v_late <= v_all);
}

#[test]
fn hydrostatic_pressure_and_quiescence() {
    hydrostatic::<1400, { 1400 * mps_core::ENTRIES_PER_PARTICLE }>("assembled matrix");
}

/// The matrix-free mode solves the same equations as the assembled matrix:
/// over the first 20 steps (0.02 s) of still water the two pressure fields
/// agree to ten times the solver's tolerance. (Later the runs part, as any
/// two roundings of a particle flow do: one particle that changes its
/// surface state changes the pressure near it by its own head; the physics
/// checks run in the assembled mode.)
#[test]
fn matrix_free_matches_assembled() {
    let (dp, pmax) = big_stack(|| {
        let mut a: Box<Small> = Box::new(Solver::new());
        let mut f: Box<Solver<1400, 0>> = Box::new(Solver::new());
        still_tank_with(&mut a, None, LinearSolverKind::Pcg);
        still_tank_with(&mut f, None, LinearSolverKind::Pcg);
        let (mut dp, mut pmax) = (0.0f32, 0.0f32);
        while a.time() < 0.02 {
            a.step().unwrap();
            f.step().unwrap();
            let (pa, pf) = (a.particles(), f.particles());
            for i in 0..a.len() {
                dp = dp.max((pa.p[i] - pf.p[i]).abs());
                pmax = pmax.max(pa.p[i].abs());
            }
        }
        (dp, pmax)
    });
    println!("matrix-free vs assembled over 0.02 s: largest pressure difference {dp:.3e} Pa of {pmax:.1} Pa");
    assert!(
        dp <= 1e-4 * pmax,
        "the two modes differ by {dp} Pa (largest pressure {pmax} Pa)"
    );
}

/// The projection operator's coefficients, kept in the matrix's spare slots
/// when they fit, give the same bits as evaluating them at every product:
/// a light body rising through the tank, 150 steps, with and without room
/// (30 000 slots hold the Laplacian's 25 000 of this tank, not the 8 500
/// more of the coefficients).
#[test]
fn cached_projection_coefficients_change_no_bit() {
    let (cached, uncached, steps) = big_stack(|| {
        let mut a: Box<Small> = Box::new(Solver::new());
        let mut b: Box<Solver<1400, 30_000>> = Box::new(Solver::new());
        still_tank_with(&mut a, Some(500.0), LinearSolverKind::Pcg);
        still_tank_with(&mut b, Some(500.0), LinearSolverKind::Pcg);
        let (mut cached, mut uncached) = (true, true);
        for step in 0..150 {
            cached &= a.step().unwrap().coefficients_cached;
            uncached &= !b.step().unwrap().coefficients_cached;
            let (pa, pb) = (a.particles(), b.particles());
            for i in 0..a.len() {
                let same = [
                    (pa.x[i], pb.x[i]),
                    (pa.y[i], pb.y[i]),
                    (pa.u[i], pb.u[i]),
                    (pa.v[i], pb.v[i]),
                    (pa.p[i], pb.p[i]),
                ]
                .iter()
                .all(|(p, q)| p.to_bits() == q.to_bits());
                assert!(same, "particle {i} differs after step {step}");
            }
        }
        (cached, uncached, a.steps())
    });
    assert!(
        cached,
        "the solver with ENTRIES_PER_PARTICLE slots did not keep the coefficients"
    );
    assert!(
        uncached,
        "the 30 000-slot solver had room for them: the test compares nothing"
    );
    assert_eq!(steps, 150);
}

/// The two-level preconditioner (`PcgCoarse`) solves the same pressure
/// system as the diagonal one (`Pcg`; to within 1e-3 of the largest
/// pressure over 20 steps), in a fraction of the iterations; it
/// lives in spare matrix slots, so without them it is a capacity error, not
/// a silent change of solver.
#[test]
fn coarse_preconditioner_same_pressure_fewer_iterations() {
    let (dp, pmax, it_pcg, it_coarse, free_err, short_err) = big_stack(|| {
        let mut a: Box<Small> = Box::new(Solver::new());
        let mut c: Box<Small> = Box::new(Solver::new());
        still_tank_with(&mut a, Some(500.0), LinearSolverKind::Pcg);
        still_tank_with(&mut c, Some(500.0), LinearSolverKind::PcgCoarse);
        let (mut it_pcg, mut it_coarse) = (0u32, 0u32);
        let (mut dp, mut pmax) = (0.0f32, 0.0f32);
        for _ in 0..20 {
            it_pcg += a.step().unwrap().iterations;
            it_coarse += c.step().unwrap().iterations;
            let (pa, pc) = (a.particles(), c.particles());
            for i in 0..a.len() {
                dp = dp.max((pa.p[i] - pc.p[i]).abs());
                pmax = pmax.max(pa.p[i].abs());
            }
        }
        let coarse = LinearSolverKind::PcgCoarse;
        let mut f: Box<Solver<1400, 0>> = Box::new(Solver::new());
        still_tank_with(&mut f, None, coarse);
        let free_err = f.step().err();
        let mut t: Box<Solver<1400, 25_500>> = Box::new(Solver::new());
        still_tank_with(&mut t, None, coarse);
        let short_err = t.step().err();
        (dp, pmax, it_pcg, it_coarse, free_err, short_err)
    });
    println!(
        "20 steps: PCG {it_pcg} iterations, two-level {it_coarse}; largest pressure difference {dp:.3e} Pa of {pmax:.1} Pa"
    );
    assert!(
        dp <= 1e-3 * pmax,
        "the two solvers differ by {dp} Pa of {pmax} Pa"
    );
    // The gain grows with the problem (the diagonal alone needs ~1/h
    // iterations): 2.6x on this 20 x 20 tank, 8x on the plate's 100 x 100.
    assert!(
        2 * it_coarse <= it_pcg,
        "two-level {it_coarse} iterations against {it_pcg}: at most half expected"
    );
    for (mode, e) in [("matrix-free", free_err), ("25 500 slots", short_err)] {
        assert!(
            matches!(e, Some(mps_core::Error::CapacityExceeded { what, .. }) if what.contains("coarse")),
            "{mode}: expected the coarse level's capacity error, got {e:?}"
        );
    }
}

#[test]
fn neutral_body_stays_put() {
    let (dy_max, l0) = big_stack(|| {
        let mut s: Box<Small> = Box::new(Small::new());
        let cfg = still_tank(&mut s, Some(1000.0));
        let y0 = s.bodies()[0].cy;
        let mut dy_max = 0.0f32;
        while s.time() < 1.0 {
            s.step().unwrap();
            dy_max = dy_max.max((s.bodies()[0].cy - y0).abs());
        }
        (dy_max, cfg.kernel.l0)
    });
    println!(
        "neutral body: largest vertical drift over 1 s {:.4} l0",
        dy_max / l0
    );
    assert!(
        dy_max < 0.5 * l0,
        "body of water's density drifted {:.3} l0",
        dy_max / l0
    );
}

/// Drops the paper's block (`BlockCase::paper`, the triangular pool) to
/// `t_end`: the lowest centre over the last 0.5 s, the lowest body particle,
/// the largest |angle| (rad), the largest energy excess (J/m) and the case.
fn drop_block(density: f32, t_end: f32) -> (f32, f32, f32, f64, BlockCase) {
    big_stack(move || {
        let mut s: Box<mps_core::BlockSolver> = Box::new(mps_core::BlockSolver::new());
        let mut case = BlockCase::paper(density);
        case.config.linear_solver.kind = LinearSolverKind::PcgCoarse;
        build_block(&mut s, &case).unwrap();
        let e0 = s.energy();
        let (mut ymin_late, mut lowest, mut tilt, mut excess) =
            (f32::MAX, f32::MAX, 0.0f32, f64::NEG_INFINITY);
        while s.time() < t_end {
            s.step().unwrap();
            let b = s.bodies()[0];
            if s.time() > t_end - 0.5 {
                ymin_late = ymin_late.min(b.cy);
            }
            tilt = tilt.max(b.angle.abs());
            excess = excess.max(s.energy().excess_over(&e0));
            let p = s.particles();
            for i in b.start..b.start + b.count {
                lowest = lowest.min(p.y[i]);
            }
        }
        (ymin_late, lowest, tilt, excess, case)
    })
}

#[test]
fn light_block_floats() {
    let (ymin_late, _, _, _, case) = drop_block(500.0, 1.5);
    let (level, l0) = (case.still_water(), case.config.kernel.l0);
    println!(
        "block 500: lowest centre over 1.0-1.5 s {ymin_late:.4} m (still-water level {level:.3} m)"
    );
    // Half the block's height is 5 l0: a floating block's centre stays
    // within that of the surface.
    assert!(
        ymin_late > level - 5.0 * l0,
        "the 500 kg/m^3 block sank: centre {ymin_late}"
    );
}

#[test]
fn heavy_block_reaches_bottom() {
    let (_, lowest, _, _, case) = drop_block(2000.0, 1.0);
    let l0 = case.config.kernel.l0;
    println!("block 2000: lowest body particle {lowest:.4} m (first fluid row at 0)");
    // At most the bottom row of water stays under it: on the triangular
    // lattice that row sits in the floor's pockets and is not squeezed out
    // (docs/impact-physics.md).
    assert!(
        lowest < 1.5 * l0,
        "the 2000 kg/m^3 block did not reach the bottom: lowest particle {lowest}"
    );
}

/// Issue 26, point 7: the neutral block (1000 kg/m^3) of the paper's layout
/// stays within 5 deg of upright for 3 s, and the run creates less than
/// 0.1 J/m of energy (`E - E0 - W`). A square start lattice fails both
/// (about 7 deg and 1.97 J/m, made as that lattice rearranges before the
/// contact). The angle of a neutral body is set by the flow's asymmetry,
/// so this pins the scheme's mirror symmetry through the entry too.
#[test]
fn neutral_block_stays_upright_and_creates_no_energy() {
    let (_, _, tilt, excess, _) = drop_block(1000.0, 3.0);
    println!(
        "block 1000 over 3 s: largest angle {:.2} deg, largest energy excess {excess:+.4} J/m",
        tilt.to_degrees()
    );
    assert!(
        tilt.to_degrees() < 5.0,
        "the neutral block turned {:.2} deg",
        tilt.to_degrees()
    );
    assert!(excess < 0.1, "the block drop created {excess:.4} J/m");
}

/// `Solver::next_dt` gives, bit for bit, the step the next `step` takes:
/// through the approach ramp, the contact and the wetting of a small
/// plate (the harness shares the time left to a run's end by it).
#[test]
fn next_dt_is_the_step_the_solver_takes() {
    use mps_core::cases::build_plate;
    let checked = big_stack(|| {
        let c = common::small_plate(2.0, 0.02);
        let mut s: Box<Solver<2600, { 2600 * mps_core::ENTRIES_PER_PARTICLE }>> =
            Box::new(Solver::new());
        build_plate(&mut s, &c).unwrap();
        let mut checked = 0;
        while s.time() < 0.032 {
            let next = s.next_dt().unwrap();
            let dt = s.step().unwrap().dt;
            assert_eq!(
                next.to_bits(),
                dt.to_bits(),
                "step {}: next_dt {next} against {dt}",
                s.steps()
            );
            checked += 1;
        }
        checked
    });
    assert!(checked > 50, "{checked} steps");
}

/// The time step's approach (issue 26): as a forced body nears the water
/// the step comes down to the body Courant step `C_b l0 / U` by at most a
/// fifth a step, not at once (a four-fold cut in one step pulled the plate
/// tank's pressure negative for that step), and it gets there before the
/// contact.
#[test]
fn a_body_approaching_the_water_lowers_the_step_gradually() {
    use mps_core::cases::build_plate;
    let (dts, c_b) = big_stack(|| {
        let c = common::small_plate(0.0, 0.02);
        let c_b = c.config.time.body_courant * c.config.kernel.l0 / c.velocity;
        let mut s: Box<Solver<2600, { 2600 * mps_core::ENTRIES_PER_PARTICLE }>> =
            Box::new(Solver::new());
        build_plate(&mut s, &c).unwrap();
        let mut dts = Vec::new();
        // The gap closes at U: 0.02 m in 25 ms.
        while s.time() < 0.028 {
            dts.push(s.step().unwrap().dt);
        }
        (dts, c_b)
    });
    let first = dts
        .iter()
        .position(|&d| d <= c_b * 1.0001)
        .expect("the body Courant step is reached");
    let largest = dts[..first].iter().cloned().fold(0.0f32, f32::max);
    println!("approach: steps of {largest:.3e} s come down to {c_b:.3e} s at step {first}; the last ten: {:?}", &dts[first.saturating_sub(10)..=first]);
    assert!(
        largest > 2.0 * c_b,
        "the step in the air ({largest}) is not above the body's ({c_b})"
    );
    for k in 1..=first {
        assert!(
            dts[k] >= 0.8 * dts[k - 1] * (1.0 - 1e-5),
            "step {k}: {} after {}",
            dts[k],
            dts[k - 1]
        );
    }
}
