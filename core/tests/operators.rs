//! Unit checks of the MPS operators, the neighbour search, the linear
//! solvers, the fixed-point kernel and the rigid-body restoration.
// The dense reference solver reads best with its textbook indices.
#![allow(clippy::needless_range_loop)]
mod common;
use common::{big_stack, body_at_rest, config_in, Rng};
use mps_core::config::GradientForm;
use mps_core::kernel::{weight, Lattice};
use mps_core::operators;
use mps_core::ppe::{Csr, Jacobi, LinearSolver, Pcg, PcgSgs, Work};
use mps_core::rigid::{BodySpec, Kinematics, Motion, Shape};
use mps_core::scalar::{Fix, Scalar};
use mps_core::{Kind, Solver};

type Lat = Solver<512, { 512 * 56 }>;

/// Direct f64 sum of eq. (5) and (7) over the positions of a 21 x 21 lattice
/// around its centre particle.
fn direct(re: f64) -> (f64, f64) {
    let (mut sw, mut swr2) = (0.0, 0.0);
    for j in -10i32..=10 {
        for i in -10i32..=10 {
            if i == 0 && j == 0 {
                continue;
            }
            let (x, y) = (i as f64 * 0.37, j as f64 * 0.37); // l0 = 0.37
            let r = (x * x + y * y).sqrt() / 0.37;
            if r < re {
                let w = re / r - 1.0;
                sw += w;
                swr2 += w * r * r;
            }
        }
    }
    (sw, swr2 / sw)
}

#[test]
fn n0_and_lambda_match_a_direct_sum() {
    for re in [2.1f32, 4.0] {
        let l = Lattice::new(re).unwrap();
        let (n0, lambda) = direct(re as f64);
        println!(
            "re = {re} l0: n0 = {:.5} (direct {n0:.5}), lambda = {:.5} l0^2 (direct {lambda:.5})",
            l.n0, l.lambda
        );
        assert!(((l.n0 as f64 - n0) / n0).abs() < 1e-6);
        assert!(((l.lambda as f64 - lambda) / lambda).abs() < 1e-6);
    }
    // Known values for re = 2.1 l0 (4 at 1, 4 at sqrt 2, 4 at 2).
    let l = Lattice::new(2.1).unwrap();
    let expect = 4.0 * (2.1 - 1.0) + 4.0 * (2.1 / 2f64.sqrt() - 1.0) + 4.0 * (2.1 / 2.0 - 1.0);
    assert!((l.n0 as f64 - expect).abs() < 1e-5);
    assert!(Lattice::new(1.0).is_none());
    assert!(Lattice::new(f32::NAN).is_none());
}

/// A 21 x 21 lattice, l0 = 1 cm, binned; returns the solver and the centre index.
fn lattice(re_small: f32, re_lap: f32) -> (Box<Lat>, usize) {
    let mut s: Box<Lat> = Box::new(Lat::new());
    let cfg = {
        let mut c = config_in(0.01, (-0.15, -0.15), (0.15, 0.15));
        c.kernel.re_small = re_small;
        c.kernel.re_lap = re_lap;
        c
    };
    s.reset(cfg).unwrap();
    s.add_rect(Kind::Fluid, -0.1, -0.1, 21, 21).unwrap();
    s.rebin().unwrap();
    (s, 10 * 21 + 10)
}

/// Runs `check(s, c, re_small, re_lap)` on a big stack on the [`lattice`]
/// of each `(re_small, re_lap)` of `radii`.
fn on_lattices(radii: [(f32, f32); 2], check: fn(&Lat, usize, f32, f32)) {
    big_stack(move || {
        for (rs, rl) in radii {
            let (s, c) = lattice(rs, rl);
            check(&s, c, rs, rl);
        }
    });
}

#[test]
fn gradient_of_linear_and_laplacian_of_quadratic_fields() {
    on_lattices([(2.1, 4.0), (4.0, 2.1)], |s, c, rs, rl| {
        let p = s.particles();
        let n = s.len();
        // Linear field 3 + 2x - 5y (Pa, m).
        let lin: Vec<f32> = (0..n).map(|i| 3.0 + 2.0 * p.x[i] - 5.0 * p.y[i]).collect();
        // Quadratic field x^2 + 3y^2 (Laplacian 8).
        let quad: Vec<f32> = (0..n)
            .map(|i| p.x[i] * p.x[i] + 3.0 * p.y[i] * p.y[i])
            .collect();
        for re_l0 in [rs, rl] {
            let lat = Lattice::new(re_l0).unwrap();
            let re = re_l0 * 0.01;
            let pmin: Vec<f32> = (0..n)
                .map(|i| operators::neighbour_min(s.grid(), &p.x, &p.y, &lin, i, re, |_| true))
                .collect();
            for form in [
                GradientForm::Printed,
                GradientForm::Stabilised,
                GradientForm::Pairwise,
            ] {
                let (gx, gy) = operators::gradient(
                    s.grid(),
                    &p.x,
                    &p.y,
                    &lin,
                    &pmin,
                    c,
                    re,
                    lat.n0,
                    form,
                    |_| true,
                );
                println!("re {re_l0}, {form:?}: grad = ({gx}, {gy})");
                // The pairwise form adds 2 P_i sum e_ij w/r^2, zero on an
                // exact lattice; the f32 positions leave ~1e-4 of it.
                let tol = if form == GradientForm::Pairwise {
                    1e-3
                } else {
                    1e-4
                };
                assert!(((gx - 2.0) / 2.0).abs() < tol, "grad x {gx}");
                assert!(((gy + 5.0) / 5.0).abs() < tol, "grad y {gy}");
            }
            let lap = operators::laplacian(
                s.grid(),
                &p.x,
                &p.y,
                &quad,
                c,
                re,
                lat.n0,
                lat.lambda * 1e-4,
                |_| true,
            );
            println!("re {re_l0}: laplacian = {lap}");
            assert!(((lap - 8.0) / 8.0).abs() < 1e-4, "laplacian {lap}");
        }
    });
}

fn brute(x: &[f32], y: &[f32], i: usize, r: f32) -> Vec<usize> {
    (0..x.len())
        .filter(|&j| {
            let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
            j != i && dx * dx + dy * dy < r * r
        })
        .collect()
}

#[test]
fn grid_search_equals_brute_force() {
    big_stack(|| {
        let mut total = 0usize;
        for seed in 1..=5u64 {
            for re in [2.1f32, 4.0] {
                let mut s: Box<Lat> = Box::new(Lat::new());
                let cfg = {
                    let mut c = config_in(0.01, (0.0, 0.0), (0.5, 0.4));
                    c.kernel.re_small = 2.1;
                    c.kernel.re_lap = re.max(2.1);
                    c.collision = None;
                    c
                };
                s.reset(cfg).unwrap();
                let h = s.grid().cell_size();
                let mut rng = Rng(seed * 7919);
                // Exactly on cell edges and at multiples of the radius.
                for k in 0..40 {
                    let x = (k % 8) as f32 * h;
                    let y = (k / 8) as f32 * h;
                    s.add_particle(Kind::Fluid, x, y).unwrap();
                    s.add_particle(Kind::Fluid, (x + re * 0.01).min(0.499), y)
                        .unwrap();
                }
                while s.len() < 500 {
                    s.add_particle(Kind::Fluid, rng.unit() * 0.499, rng.unit() * 0.399)
                        .unwrap();
                }
                s.rebin().unwrap();
                let p = s.particles();
                let n = s.len();
                for i in 0..n {
                    for radius in [2.1f32 * 0.01, re * 0.01] {
                        let mut got = Vec::new();
                        s.grid()
                            .for_each_neighbour(&p.x, &p.y, i, radius, |j, _, _, _| got.push(j));
                        let mut sorted = got.clone();
                        sorted.sort();
                        let want = brute(&p.x[..n], &p.y[..n], i, radius);
                        assert_eq!(sorted, want, "seed {seed}, particle {i}, radius {radius}");
                        total += want.len();
                    }
                }
            }
        }
        println!("grid search: {total} neighbour pairs checked");
        assert!(total > 10_000);
    });
}

#[test]
fn out_of_domain_fluid_is_dropped_and_counted() {
    big_stack(|| {
        let (mut s, _) = lattice(2.1, 4.0);
        s.set_position(0, 5.0, 0.0).unwrap();
        s.set_position(1, f32::NAN, 0.0).unwrap();
        s.rebin().unwrap();
        assert!(!s.is_active(0) && !s.is_active(1) && s.is_active(2));
        let r = s.step().unwrap();
        assert_eq!(r.out_of_domain, 2);
    });
}

/// Dense Gaussian elimination in f64.
fn dense_solve(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a.to_vec();
    let mut x = b.to_vec();
    for k in 0..n {
        let piv = (k..n)
            .max_by(|&i, &j| m[i][k].abs().partial_cmp(&m[j][k].abs()).unwrap())
            .unwrap();
        m.swap(k, piv);
        x.swap(k, piv);
        for i in k + 1..n {
            let f = m[i][k] / m[k][k];
            for j in k..n {
                m[i][j] -= f * m[k][j];
            }
            x[i] -= f * x[k];
        }
    }
    for k in (0..n).rev() {
        let mut s = x[k];
        for j in k + 1..n {
            s -= m[k][j] * x[j];
        }
        x[k] = s / m[k][k];
    }
    x
}

#[test]
fn jacobi_pcg_and_sgs_pcg_match_a_dense_solve() {
    const N: usize = 24;
    for seed in 1..=3u64 {
        let mut rng = Rng(seed * 104729);
        // A random symmetric PPE-like matrix: A_ij = -a_ij (a > 0, sparse),
        // A_ii = sum a_ij + c_i with c_i > 0.
        let mut w = vec![vec![0.0f32; N]; N];
        for i in 0..N {
            for j in i + 1..N {
                if rng.unit() < 0.3 {
                    let a = 0.1 + rng.unit();
                    w[i][j] = a;
                    w[j][i] = a;
                }
            }
        }
        let mut csr: Box<Csr<N, { N * N }>> = Box::new(Csr::new());
        csr.clear(N);
        let mut dense = vec![vec![0.0f64; N]; N];
        for i in 0..N {
            let c = 0.05 + 0.2 * rng.unit();
            let mut d = c;
            for j in 0..N {
                if w[i][j] > 0.0 {
                    csr.push(j, w[i][j]).unwrap();
                    dense[i][j] = -(w[i][j] as f64);
                    d += w[i][j];
                }
            }
            csr.end_row(i, d, c).unwrap();
            dense[i][i] = d as f64;
        }
        let b: Vec<f32> = (0..N).map(|_| rng.unit() * 2.0 - 0.5).collect();
        let exact = dense_solve(&dense, &b.iter().map(|v| *v as f64).collect::<Vec<_>>());
        let norm = exact.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut work: Box<Work<N>> = Box::new(Work::new());
        for name in ["jacobi", "pcg", "pcg_sgs"] {
            let mut x = [0.0f32; N];
            let rep = match name {
                "jacobi" => Jacobi::solve(&*csr, &b, &mut x, &mut work, 1e-5, 20000),
                "pcg" => Pcg::solve(&*csr, &b, &mut x, &mut work, 1e-5, 200),
                _ => PcgSgs::solve(&*csr, &b, &mut x, &mut work, 1e-5, 200),
            };
            // The bits of the solution, to compare storage layouts run to run.
            let bits = x.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, v| {
                (h ^ v.to_bits() as u64).wrapping_mul(0x0100_0000_01b3)
            });
            let err = x
                .iter()
                .zip(&exact)
                .map(|(a, e)| (*a as f64 - e).powi(2))
                .sum::<f64>()
                .sqrt()
                / norm;
            println!(
                "seed {seed} {name}: {} iterations, residual {:.1e}, error {err:.1e}, x bits {bits:016x}",
                rep.iterations, rep.residual
            );
            assert!(rep.converged, "{name} did not converge");
            assert!(err < 1e-4, "{name} error {err}");
            if name != "jacobi" {
                assert!(rep.iterations <= 2 * N as u32);
            }
        }
    }
}

#[test]
fn fixed_point_kernel_matches_f32() {
    let mut worst = 0.0f32;
    for re in [2.1f32, 4.0] {
        let mut r = 0.05f32;
        while r < re + 0.5 {
            let w32 = weight(r, re);
            let wfx = weight(Fix::from_f32(r), Fix::from_f32(re)).to_f32();
            // Absolute error where w <= 1, relative above (w grows like 1/r).
            let err = (wfx - w32).abs() / w32.max(1.0);
            worst = worst.max(err);
            assert!(err < 1e-3, "re {re}, r {r}: f32 {w32}, fixed {wfx}");
            r += 0.001;
        }
    }
    println!("fixed-point kernel: worst error {worst:.2e}");
    // Integer square root.
    for v in [0u64, 1, 2, 3, 4, 15, 16, 17, 1 << 40, u64::MAX] {
        let s = mps_core::scalar::isqrt_u64(v) as u128;
        assert!(s * s <= v as u128 && (s + 1) * (s + 1) > v as u128);
    }
}

#[test]
fn fixed_point_number_density_matches_f32() {
    big_stack(|| {
        let (mut s, c) = lattice(2.1, 4.0);
        let mut rng = Rng(42);
        // Disturb the lattice so distances are not only lattice values.
        for i in 0..s.len() {
            let p = s.particles();
            let (x, y) = (
                p.x[i] + (rng.unit() - 0.5) * 0.003,
                p.y[i] + (rng.unit() - 0.5) * 0.003,
            );
            s.set_position(i, x, y).unwrap();
        }
        s.rebin().unwrap();
        for i in [c, c + 1, c - 21, 0, 5] {
            for re in [2.1f32, 4.0] {
                let nf: f32 = s.number_density_in::<f32>(i, re).unwrap();
                let nx: Fix = s.number_density_in::<Fix>(i, re).unwrap();
                let err = (nx.to_f32() - nf).abs() / nf;
                assert!(err < 1e-3, "particle {i}, re {re}: f32 {nf}, fixed {nx}");
            }
        }
    });
}

#[test]
fn rigid_restoration_keeps_pair_distances() {
    let l0 = 0.01f32;
    let spec = BodySpec {
        cx: 0.3,
        cy: -0.2,
        nx: 10,
        ny: 6,
        angle: 0.3,
        motion: Motion::Free { density: 800.0 },
        shape: Shape::Rectangle,
    };
    let mut b = body_at_rest(spec, 60);
    let (mut x, mut y, mut u, mut v) = ([0f32; 60], [0f32; 60], [0f32; 60], [0f32; 60]);
    b.place(l0, &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v));
    let d0: Vec<f32> = (0..60)
        .flat_map(|i| (0..60).map(move |j| (i, j)))
        .map(|(i, j)| ((x[i] - x[j]).powi(2) + (y[i] - y[j]).powi(2)).sqrt())
        .collect();
    let mut rng = Rng(9);
    let dt = 1e-3;
    for _ in 0..50 {
        // Disturb velocities and positions as a fluid step would.
        for i in 0..60 {
            u[i] += (rng.unit() - 0.5) * 0.5 + 0.2;
            v[i] += (rng.unit() - 0.5) * 0.5 - 0.1;
            x[i] += dt * u[i] + (rng.unit() - 0.5) * 1e-4;
            y[i] += dt * v[i] + (rng.unit() - 0.5) * 1e-4;
        }
        b.project(l0, dt, &mut Kinematics::new(&mut x, &mut y, &mut u, &mut v));
    }
    let mut worst = 0.0f32;
    for i in 0..60 {
        for j in 0..60 {
            let d = ((x[i] - x[j]).powi(2) + (y[i] - y[j]).powi(2)).sqrt();
            worst = worst.max((d - d0[i * 60 + j]).abs());
        }
    }
    println!("rigid restoration: worst pair-distance change {:.2e} l0 after 50 rounds (body moved to ({:.3}, {:.3}), angle {:.3})", worst / l0, b.cx, b.cy, b.angle);
    assert!(worst < 1e-5 * l0);
    assert!((b.cx - 0.3).abs() > 1e-3, "the body should have moved");
    // Velocities are rigid: u_i = T + omega x q_i.
    for i in 0..60 {
        let (qx, qy) = (x[i] - b.cx, y[i] - b.cy);
        assert!((u[i] - (b.vx - b.omega * qy)).abs() < 1e-4);
        assert!((v[i] - (b.vy + b.omega * qx)).abs() < 1e-4);
    }
}

/// `Csr::build` (which, with the `parallel` feature, builds the two halves
/// of the rows on two threads and moves the second half down) gives the
/// slots that `push`/`end_row` in order give: the same product bit for bit,
/// the same diagonal, and the same capacity error; also when the first half
/// overflows its half of the slots and the rows are built again in one pass.
#[test]
fn csr_build_in_halves_matches_rows_in_order() {
    use mps_core::ppe::{Csr, Operator};
    const R: usize = 3000;
    // Dense first half (6 entries a row), sparse second (1): 16 500 slots,
    // 12 000 of them in the first half.
    let entries = |i: usize| if i < R / 2 { 6 } else { 1 };
    let entry = |i: usize, k: usize| {
        (
            (i * 7 + k * 13) % R,
            0.5 + (i % 11) as f32 + k as f32 * 0.25,
        )
    };
    fn check<const M: usize>(
        entries: &(dyn Fn(usize) -> usize + Sync),
        entry: &(dyn Fn(usize, usize) -> (usize, f32) + Sync),
    ) -> Result<[u32; 4], mps_core::Error> {
        let mut a: Box<Csr<R, M>> = Box::new(Csr::new());
        a.clear(R);
        let mut b_ref = [0.0f32; R];
        let mut ordered = Ok(());
        for i in 0..R {
            for k in 0..entries(i) {
                let (j, v) = entry(i, k);
                if let Err(e) = a.push(j, v) {
                    ordered = Err(e);
                }
            }
            if ordered.is_ok() {
                ordered = a.end_row(i, 10.0 + i as f32, 0.5);
            }
            b_ref[i] = i as f32 * 0.1;
            if ordered.is_err() {
                break;
            }
        }
        let x: Vec<f32> = (0..R).map(|i| ((i * 37) % 101) as f32 * 0.01).collect();
        let mut y_ref = vec![0.0f32; R];
        if ordered.is_ok() {
            a.apply(&x, &mut y_ref);
        }
        let diag_ref: Vec<f32> = a.diag().to_vec();
        let mut b = Box::new(Csr::<R, M>::new());
        let mut b_out = [0.0f32; R];
        let built = b.build(R, &mut b_out, |rows, w, out| {
            for (o, i) in rows.enumerate() {
                for k in 0..entries(i) {
                    let (j, v) = entry(i, k);
                    w.push(j, v)?;
                }
                w.end_row(i, 10.0 + i as f32, 0.5)?;
                out[o] = i as f32 * 0.1;
            }
            Ok(())
        });
        assert_eq!(ordered, built, "M = {M}: the same outcome");
        built?;
        let mut y = vec![0.0f32; R];
        b.apply(&x, &mut y);
        let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&y), bits(&y_ref), "M = {M}: the same product");
        assert_eq!(
            bits(b.diag()),
            bits(&diag_ref),
            "M = {M}: the same diagonal"
        );
        assert_eq!(
            bits(&b_out),
            bits(&b_ref),
            "M = {M}: the same right-hand side"
        );
        assert_eq!(b.entries(), a.entries());
        Ok([
            y[0].to_bits(),
            y[R - 1].to_bits(),
            b.entries() as u32,
            b.slots() as u32,
        ])
    }
    // Room for both halves in their halves of the slots.
    let roomy = check::<40_000>(&entries, &entry).unwrap();
    // The first half (12 000 slots) overflows 10 000: built again in one pass.
    let tight = check::<20_000>(&entries, &entry).unwrap();
    assert_eq!(roomy, tight);
    assert_eq!(tight[3], 16_500);
    // Too few slots for the whole matrix: the ordered build's error.
    assert!(matches!(
        check::<16_000>(&entries, &entry),
        Err(mps_core::Error::CapacityExceeded { .. })
    ));
}

/// `operators::surrounded` (the diagnostic behind `StepReport::
/// surface_enclosed`): on a 21 x 21 square block at the small radius every
/// particle of the interior and of the row under the top is surrounded (its
/// neighbours fill all eight 45 deg sectors), and no particle of the block's
/// edges or corners is.
#[test]
fn surrounded_is_the_interior_of_a_lattice() {
    on_lattices([(2.1, 4.0), (3.1, 3.1)], |s, c, rs, _| {
        let p = s.particles();
        let re = rs * 0.01;
        let all = |_: usize| true;
        let at = |ix: usize, iy: usize| iy * 21 + ix;
        assert!(operators::surrounded(s.grid(), &p.x, &p.y, c, re, all));
        for k in 1..20 {
            // Edges and corners: a half-plane or a quadrant is empty.
            for i in [at(k, 0), at(k, 20), at(0, k), at(20, k)] {
                assert!(
                    !operators::surrounded(s.grid(), &p.x, &p.y, i, re, all),
                    "re {rs}: edge particle {i}"
                );
            }
            // One row in: all eight sectors are filled.
            for i in [at(k, 19), at(k, 1), at(1, k), at(19, k)] {
                assert!(
                    operators::surrounded(s.grid(), &p.x, &p.y, i, re, all),
                    "re {rs}: particle {i}, one row in"
                );
            }
        }
        // Excluding the neighbours above empties the upper sectors.
        let below = |j: usize| p.y[j] <= p.y[c];
        assert!(!operators::surrounded(s.grid(), &p.x, &p.y, c, re, below));
    });
}

#[test]
fn widest_gap_counts_empty_sectors_around_the_circle() {
    use operators::widest_gap;
    assert_eq!(widest_gap(0xFF), 0);
    assert_eq!(widest_gap(0), 8);
    assert_eq!(widest_gap(0b1111_1110), 1);
    // A flat surface: sectors 1, 2, 3 (NE, N, NW) empty.
    assert_eq!(widest_gap(0b1111_0001), 3);
    // Wrapping around sector 0: 7 and 0 empty.
    assert_eq!(widest_gap(0b0111_1110), 2);
    // Two single gaps are not a quarter-plane.
    assert_eq!(widest_gap(0b1110_1110), 1);
}
