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
//! `A_c` is built from products of the operator itself (whatever it is:
//! the assembled Laplacian, the matrix-free one, the projection operator)
//! by probing: an aggregate couples only to the aggregates around it (the
//! operators reach at most two cells, one aggregate), so nine products with
//! the indicator vectors of the nine aggregate classes `(ax mod 3, ay mod 3)`
//! give every entry. It is factored by a banded Cholesky factorisation in
//! f64 (aggregates numbered row by row, so the band is about one aggregate
//! row wide). Everything runs in a fixed order: the same bits on every
//! target.
//!
//! Storage: the slots the PPE matrix leaves free ([`crate::ppe::Csr::split_spare`]);
//! a capacity error when they do not fit.

use crate::error::{Error, Param};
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
        if nx == 0 || ny == 0 || flags.len() < n || v.len() < n || w.len() < n {
            return Err(Error::InvalidParameter {
                name: Param::CoarseLevel,
                reason: "needs a configured grid and vectors of the operator's rows",
            });
        }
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
        if nc == 0 {
            return Err(Error::InvalidParameter {
                name: Param::CoarseLevel,
                reason: "no unknowns",
            });
        }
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
        // Probing: A applied to the indicator of each aggregate class.
        let w_of = |ax: u32, ay: u32| map[(ay * nax + ax) as usize];
        for (px, py) in (0..9u32).map(|k| (k % 3, k / 3)) {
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

    /// `z = r / diag + P A_c^-1 P^T r`.
    pub fn apply(&mut self, diag: &[f32], r: &[f32], z: &mut [f32]) {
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
        for i in 0..n {
            let j = self.agg[i];
            if j != NONE {
                z[i] += rc[j as usize];
            }
        }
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
                if !(s > 0.0) {
                    return Err(Error::InvalidParameter {
                        name: Param::CoarseLevel,
                        reason: "the coarse operator is not positive definite",
                    });
                }
                f[j * w + band] = sqrtf(s as f32);
            } else {
                f[j * w + band - (j - k)] = (s / f[k * w + band] as f64) as f32;
            }
        }
    }
    Ok(())
}
