//! A two-level preconditioner for the pressure solve (9): the diagonal plus
//! a coarse correction on aggregates of the neighbour grid's cells,
//!
//! `z = D^-1 r + P A_c^-1 P^T r`,
//!
//! with `P` the piecewise-constant prolongation from aggregates of 2 x 2 grid
//! cells (about 18 particles at the paper's radii) to the unknowns and
//! `A_c = P^T A P` the Galerkin coarse operator (additive two-level Schwarz;
//! Toselli & Widlund, *Domain Decomposition Methods*, 2005, ch. 2-3). Both
//! terms are symmetric positive definite, so CG stays CG. The diagonal alone
//! needs about `1/h` iterations on the pressure's smooth modes; the coarse
//! term removes most of them.
//!
//! `A_c` is summed from the operator's own entries when it can list them
//! ([`crate::ppe::Operator::coarse_lister`]: the assembled Laplacian, and
//! the projection operator with its cached coefficients), in one pass and
//! no products. Otherwise (the matrix-free operator, an uncached
//! projection) it is built by probing: an aggregate couples only to the
//! aggregates around it (the operators reach at most two cells, one
//! aggregate), so nine products with the indicator vectors of the nine
//! aggregate classes `(ax mod 3, ay mod 3)` give every entry. Both give the
//! same matrix to f32 rounding (unit test below). It is factored by a
//! banded Cholesky factorisation in f64 (aggregates numbered row by row, so
//! the band is about one aggregate row wide). Everything runs in a fixed
//! order: the same bits on every target.
//!
//! Storage: the slots the PPE matrix leaves free ([`crate::ppe::Csr::split_spare`]);
//! a capacity error when they do not fit.

use crate::error::{require, Error, Param};
use crate::grid::{Grid, NO_CELL};
use crate::math::sqrtf;
use crate::particles::{ACTIVE, UNKNOWN};
use crate::ppe::Operator;

/// Aggregate of a row that is not in the coarse level.
const NONE: u16 = u16::MAX;

/// Aggregate coordinates of grid cell `c` (`nx` cells per row).
#[inline(always)]
fn agg_xy(c: u32, nx: u32) -> (u32, u32) {
    ((c % nx) / 2, (c / nx) / 2)
}

/// The coarse level of one solve: which aggregate each row belongs to and
/// the Cholesky factor of `A_c`.
pub struct Coarse<'a> {
    /// Aggregate of each row ([`NONE`] off the unknowns).
    agg: &'a [u16],
    /// Lower band of the factor, `band + 1` values per aggregate: row `J`
    /// holds `L[J][J - band ..= J]`.
    factor: &'a [f32],
    /// Coarse right side and solution (scratch).
    rc: &'a mut [f32],
    /// Aggregates.
    nc: usize,
    /// Half band width.
    band: usize,
}

/// Slots a coarse level needs for a grid of `nx x ny` cells, `rows` rows,
/// `nc` aggregates and half band `band`: `(u16 slots, f32 slots)`.
fn needs(nx: u32, ny: u32, rows: usize, nc: usize, band: usize) -> (usize, usize) {
    let nf = (nx.div_ceil(2) * ny.div_ceil(2)) as usize;
    (nf + rows, nc * (band + 1) + nc)
}

impl<'a> Coarse<'a> {
    /// Builds the coarse level of operator `a` over the unknowns of `flags`
    /// binned in `grid`, in the slots `col` and `val`; `v` and `w` are
    /// scratch vectors of at least `a.rows()` values.
    #[allow(clippy::too_many_arguments)]
    pub fn build<const N: usize, A: Operator>(
        a: &A,
        grid: &Grid<N>,
        flags: &[u8],
        col: &'a mut [u16],
        val: &'a mut [f32],
        v: &mut [f32],
        w: &mut [f32],
    ) -> Result<Self, Error> {
        let n = a.rows();
        let (nx, ny) = grid.dims();
        require(
            nx != 0 && ny != 0 && flags.len() >= n && v.len() >= n && w.len() >= n,
            Param::CoarseLevel,
            "needs a configured grid and vectors of the operator's rows",
        )?;
        let nax = nx.div_ceil(2);
        let nf = (nax * ny.div_ceil(2)) as usize;
        let exceeded = |cap: usize| Error::CapacityExceeded {
            what: "coarse pressure level (spare matrix slots)",
            capacity: cap,
        };
        if col.len() < nf + n {
            return Err(exceeded(col.len()));
        }
        let (map, rest) = col.split_at_mut(nf);
        let agg = &mut rest[..n];
        // Aggregates that hold an unknown, numbered row by row.
        map.iter_mut().for_each(|m| *m = NONE);
        let unknown = |i: usize| flags[i] & (UNKNOWN | ACTIVE) == (UNKNOWN | ACTIVE);
        for i in 0..n {
            let c = grid.cell_of(i);
            if unknown(i) && c != NO_CELL {
                let (ax, ay) = agg_xy(c, nx);
                map[(ay * nax + ax) as usize] = 0;
            }
        }
        let mut nc = 0usize;
        for m in map.iter_mut() {
            if *m != NONE {
                if nc >= NONE as usize {
                    return Err(exceeded(NONE as usize));
                }
                *m = nc as u16;
                nc += 1;
            }
        }
        require(nc != 0, Param::CoarseLevel, "no unknowns")?;
        // Half band: the farthest coupled aggregate in the numbering.
        let nay = ny.div_ceil(2);
        let mut band = 0usize;
        for ay in 0..nay {
            for ax in 0..nax {
                let j = map[(ay * nax + ax) as usize];
                if j == NONE {
                    continue;
                }
                for (dx, dy) in [(1i32, 0i32), (-1, 1), (0, 1), (1, 1)] {
                    let (bx, by) = (ax as i32 + dx, ay as i32 + dy);
                    if bx < 0 || bx >= nax as i32 || by >= nay as i32 {
                        continue;
                    }
                    let k = map[(by as u32 * nax + bx as u32) as usize];
                    if k != NONE {
                        band = band.max(k as usize - j as usize);
                    }
                }
            }
        }
        let (_, fneed) = needs(nx, ny, n, nc, band);
        if val.len() < fneed {
            return Err(exceeded(val.len()));
        }
        for i in 0..n {
            let c = grid.cell_of(i);
            agg[i] = if unknown(i) && c != NO_CELL {
                let (ax, ay) = agg_xy(c, nx);
                map[(ay * nax + ax) as usize]
            } else {
                NONE
            };
        }
        let (factor, rest) = val.split_at_mut(nc * (band + 1));
        let rc = &mut rest[..nc];
        factor.iter_mut().for_each(|f| *f = 0.0);
        // The operator's own entries when it lists them (one pass, no
        // products); else probing. With the `parallel` feature the two
        // halves of the coarse rows are listed on two threads, each into
        // its own rows of the band: each entry gets its terms in the same
        // order either way ([`crate::ppe::CoarseEntries`]).
        let agg = &*agg;
        let (listed, in_band) = match a.coarse_lister() {
            None => (false, true),
            Some(lister) => {
                // Rows `rows` of the band into `part` (which starts at row
                // `rows.start`): whether listed, and whether in the band.
                let list = |rows: core::ops::Range<usize>, part: &mut [f32]| {
                    let (first, mut in_band) = (rows.start, true);
                    let listed = lister.list(agg, rows, &mut |i, j, v| {
                        if j <= i {
                            if i - j <= band && i < nc {
                                part[(i - first) * (band + 1) + band - (i - j)] += v;
                            } else {
                                in_band = false;
                            }
                        }
                    });
                    (listed, in_band)
                };
                if crate::par::splits(n) {
                    let half = nc / 2;
                    let (fa, fb) = factor.split_at_mut(half * (band + 1));
                    let ((la, ba), (lb, bb)) =
                        crate::par::both(|| list(0..half, fa), || list(half..nc, fb));
                    (la && lb, ba && bb)
                } else {
                    list(0..nc, factor)
                }
            }
        };
        let probe = !(listed && in_band);
        if probe {
            factor.iter_mut().for_each(|f| *f = 0.0);
        }
        // Probing: A applied to the indicator of each aggregate class.
        let w_of = |ax: u32, ay: u32| map[(ay * nax + ax) as usize];
        for (px, py) in (0..9u32).map(|k| (k % 3, k / 3)).filter(|_| probe) {
            for i in 0..n {
                v[i] = 0.0;
                let c = grid.cell_of(i);
                if agg[i] != NONE {
                    let (ax, ay) = agg_xy(c, nx);
                    if ax % 3 == px && ay % 3 == py {
                        v[i] = 1.0;
                    }
                }
            }
            a.apply(&v[..n], &mut w[..n]);
            for i in 0..n {
                let jc = agg[i];
                if jc == NONE || w[i] == 0.0 {
                    continue;
                }
                let (ax, ay) = agg_xy(grid.cell_of(i), nx);
                // The one aggregate of this class within one of (ax, ay).
                let off = |a: u32, p: u32| match (p + 3 - a % 3) % 3 {
                    0 => 0i32,
                    1 => 1,
                    _ => -1,
                };
                let (bx, by) = (ax as i32 + off(ax, px), ay as i32 + off(ay, py));
                if bx < 0 || by < 0 || bx >= nax as i32 || by >= nay as i32 {
                    continue;
                }
                let ic = w_of(bx as u32, by as u32);
                if ic == NONE || ic > jc {
                    continue; // the upper triangle: the lower one holds it
                }
                let (j, k) = (jc as usize, ic as usize);
                factor[j * (band + 1) + band - (j - k)] += w[i];
            }
        }
        cholesky(factor, nc, band)?;
        Ok(Coarse {
            agg,
            factor,
            rc,
            nc,
            band,
        })
    }

    /// `z = r / diag + P A_c^-1 P^T r`, and `r . z` in the order of
    /// [`crate::ppe::dot`] (taken in the prolongation's pass, [`crate::ppe::ordered_sums`]).
    pub fn apply(&mut self, diag: &[f32], r: &[f32], z: &mut [f32]) -> f32 {
        let n = self.agg.len().min(r.len()).min(z.len()).min(diag.len());
        let rc = &mut *self.rc;
        rc.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            z[i] = r[i] / diag[i];
            let j = self.agg[i];
            if j != NONE {
                rc[j as usize] += r[i];
            }
        }
        let (b, l) = (self.band, self.factor);
        let w = b + 1;
        // L y = rc, then L^T x = y, in place.
        for j in 0..self.nc {
            let k0 = j.saturating_sub(b);
            let mut s = rc[j];
            for k in k0..j {
                s -= l[j * w + b - (j - k)] * rc[k];
            }
            rc[j] = s / l[j * w + b];
        }
        for j in (0..self.nc).rev() {
            let s = rc[j] / l[j * w + b];
            rc[j] = s;
            let k0 = j.saturating_sub(b);
            for k in k0..j {
                rc[k] -= l[j * w + b - (j - k)] * s;
            }
        }
        let agg = self.agg;
        crate::ppe::ordered_sums(n, |i| {
            let j = agg[i];
            if j != NONE {
                z[i] += rc[j as usize];
            }
            [r[i] * z[i]]
        })[0]
    }

    /// Aggregates of the coarse level.
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn aggregates(&self) -> usize {
        self.nc
    }
}

/// In-place banded Cholesky factorisation `A = L L^T` of the lower band
/// (`band + 1` values per row), accumulated in f64.
fn cholesky(f: &mut [f32], n: usize, band: usize) -> Result<(), Error> {
    let w = band + 1;
    for j in 0..n {
        let j0 = j.saturating_sub(band);
        for k in j0..=j {
            // A_jk - sum_m L_jm L_km over the columns both rows hold.
            let m0 = j0.max(k.saturating_sub(band));
            let mut s = f[j * w + band - (j - k)] as f64;
            for m in m0..k {
                s -= f[j * w + band - (j - m)] as f64 * f[k * w + band - (k - m)] as f64;
            }
            if k == j {
                require(
                    s > 0.0,
                    Param::CoarseLevel,
                    "the coarse operator is not positive definite",
                )?;
                f[j * w + band] = sqrtf(s as f32);
            } else {
                f[j * w + band - (j - k)] = (s / f[k * w + band] as f64) as f32;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Kind;
    use crate::ppe::{Csr, Densities, Operator, ParticleView, Projection, ProjectionParts, Work};

    /// The operator with its entry list hidden: the coarse level probes it.
    struct Probed<'a, A: Operator>(&'a A);

    impl<A: Operator> Operator for Probed<'_, A> {
        fn rows(&self) -> usize {
            self.0.rows()
        }
        fn diag(&self) -> &[f32] {
            self.0.diag()
        }
        fn apply(&self, x: &[f32], y: &mut [f32]) {
            self.0.apply(x, y)
        }
        fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
            self.0.jacobi_sweep(b, x, out)
        }
        fn sgs(&self, r: &[f32], z: &mut [f32]) {
            self.0.sgs(r, z)
        }
    }

    const N: usize = 200;
    const M: usize = N * 96;

    /// A jittered 12 x 12 water lattice on a wall row, its top row on the
    /// free surface, with the Laplacian (at 3.1 l0) assembled as the
    /// solver does and the projection operator around it (blend 0.5).
    /// Checks that the coarse operator from the listed entries preconditions
    /// as the probed one does, to f32 rounding.
    #[test]
    fn listed_coarse_entries_equal_probing() {
        let l0 = 0.01f32;
        let (re_s, re_l) = (2.1 * l0, 3.1 * l0);
        let (mut x, mut y) = ([0.0f32; N], [0.0f32; N]);
        let (mut flags, mut kind) = ([0u8; N], [Kind::Fluid; N]);
        let mut n = 0;
        let mut seed = 12345u32;
        let mut jitter = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            ((seed >> 8) as f32 / (1u32 << 24) as f32 - 0.5) * 0.2 * l0
        };
        for j in 0..13 {
            for i in 0..12 {
                x[n] = (i as f32 + 0.5) * l0 + if j > 0 { jitter() } else { 0.0 };
                y[n] = j as f32 * l0 + if j > 0 { jitter() } else { 0.0 };
                kind[n] = if j == 0 { Kind::Wall } else { Kind::Fluid };
                flags[n] = ACTIVE | if j == 12 { 0 } else { UNKNOWN };
                n += 1;
            }
        }
        let mut grid: Grid<N> = Grid::new();
        grid.configure(-0.03, -0.03, 0.15, 0.15, re_s).unwrap();
        grid.bin(&x, &y, n, |i| flags[i] & ACTIVE != 0, |_| {});
        let densities = Densities {
            rho: 1000.0,
            body: [1000.0; crate::capacity::MAX_BODIES],
        };
        let (coef, comp) = (3.0e4f32, 2.0f32);
        let mut a: Csr<N, M> = Csr::new();
        a.clear(n);
        for i in 0..n {
            if flags[i] & UNKNOWN == 0 {
                a.end_row(i, 1.0, 1.0).unwrap();
                continue;
            }
            let (mut sum, mut dir) = (0.0f32, 0.0f32);
            let mut entries = [(0usize, 0.0f32); 64];
            let mut ne = 0;
            grid.for_each_neighbour(&x, &y, i, re_l, |j, _, _, r2| {
                let c = crate::ppe::pair_coefficient(coef, r2, re_l, 1000.0, 1000.0);
                sum += c;
                if flags[j] & UNKNOWN == 0 {
                    dir += c;
                } else {
                    entries[ne] = (j, c);
                    ne += 1;
                }
            });
            for &(j, c) in &entries[..ne] {
                a.push(j, c).unwrap();
            }
            a.end_row(i, sum + comp, dir + comp).unwrap();
        }
        let parts = || ProjectionParts {
            particles: ParticleView {
                grid: &grid,
                x: &x,
                y: &y,
                flags: &flags,
                kind: &kind,
                body: &[0u8; N],
                densities,
            },
            free: [false; crate::capacity::MAX_BODIES],
            re: re_s,
            c0: 2.0 / 6.0,
            rows: n,
            cache: None,
        };
        let (lap, col, val) = a.split_spare();
        let fill = parts().fill_cache(col, val).expect("room for the cache");
        let (cache_col, coarse_col) = col.split_at_mut(fill.slots);
        let (cache_val, coarse_val) = val.split_at_mut(fill.slots);
        let (cache_val, scratch) = cache_val.split_at_mut(fill.row_slots);
        let op = Projection::new(
            parts().with_cache(cache_col, cache_val, fill),
            &lap,
            0.5,
            comp,
            scratch,
        );
        let mut w: Work<N> = Work::new();
        // A smooth residual plus a rough one: both parts of A_c matter.
        let r: [f32; N] = core::array::from_fn(|i| {
            if i < n {
                1.0 + 0.3 * ((i * 7) % 11) as f32
            } else {
                0.0
            }
        });
        let (mut z1, mut z2) = ([0.0f32; N], [0.0f32; N]);
        {
            let (c1, v1) = (&mut coarse_col[..], &mut coarse_val[..]);
            let mut listed = Coarse::build(&op, &grid, &flags, c1, v1, &mut w.d, &mut w.q).unwrap();
            let _ = listed.apply(op.diag(), &r[..n], &mut z1[..n]);
        }
        {
            let probed = Probed(&op);
            let mut probing = Coarse::build(
                &probed, &grid, &flags, coarse_col, coarse_val, &mut w.d, &mut w.q,
            )
            .unwrap();
            let _ = probing.apply(op.diag(), &r[..n], &mut z2[..n]);
        }
        // The coarse corrections alone (the diagonal part is the same).
        let d = op.diag();
        let cc = |z: &[f32], i: usize| z[i] - r[i] / d[i];
        let scale = (0..n).fold(0.0f32, |m, i| m.max(cc(&z2, i).abs()));
        let diff = (0..n).fold(0.0f32, |m, i| m.max((cc(&z1, i) - cc(&z2, i)).abs()));
        assert!(scale > 0.0);
        assert!(
            diff <= 1e-4 * scale,
            "listed and probed coarse levels differ by {diff} of {scale}"
        );
        coarse_rows_listed_in_two_parts_give_one_listing(&op, n);
    }

    /// The two threads of [`Coarse::build`] list the two halves of the
    /// coarse rows: summed in two parts, every entry must have the bits of
    /// one listing (each entry gets its terms in the same order).
    fn coarse_rows_listed_in_two_parts_give_one_listing(op: &dyn Operator, n: usize) {
        const NC: usize = 16;
        let agg: [u16; N] =
            core::array::from_fn(|i| if i < n { (i * NC / n) as u16 } else { u16::MAX });
        let lister = op
            .coarse_lister()
            .expect("the cached projection lists its entries");
        let mut one = [[0.0f32; NC]; NC];
        assert!(lister.list(&agg, 0..NC, &mut |i, j, v| one[i][j] += v));
        for half in [1, NC / 2, NC - 3] {
            let mut two = [[0.0f32; NC]; NC];
            for rows in [0..half, half..NC] {
                let r = rows.clone();
                assert!(lister.list(&agg, rows, &mut |i, j, v| {
                    assert!(r.contains(&i), "row {i} listed outside {r:?}");
                    two[i][j] += v
                }));
            }
            for i in 0..NC {
                for j in 0..NC {
                    assert_eq!(
                        one[i][j].to_bits(),
                        two[i][j].to_bits(),
                        "entry ({i}, {j}), cut at {half}"
                    );
                }
            }
        }
        assert!(
            one.iter().flatten().filter(|v| **v != 0.0).count() > NC,
            "entries off the diagonal"
        );
    }
}
