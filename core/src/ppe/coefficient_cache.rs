//! The projection operator's coefficients evaluated once per solve
//! ([`CoefficientCache`], [`ProjectionParts::fill_cache`]), in the slots the
//! Laplacian leaves free.

use super::*;
use core::ops::Range;

/// The coefficients `c_jk = (d/n0) w (r_k - r_j) / r^2` of
/// [`ProjectionParts`], evaluated once per solve.
///
/// One row per particle in order, each `2 + 2 n` slots: a header
/// `[n | B_x] [b | B_y]`, with `B_j = sum_k c_jk` summed in the grid's
/// order and `b` the neighbours with an index below `j`; then per
/// neighbour, in the grid's order, `[k | c_x] [q | c_y]`, where the `q` of
/// the `r`-th pair names the pair that is `r`-th by neighbour index (the
/// order in which the scatter of the product reaches a row, so that the
/// product can gather it instead, with the same bits). Rows that are never
/// read have `n = 0`. After the rows, [`ProjectionParts::fill_cache`]
/// reserves the product's scratch, [`SCRATCH_PER_ROW`] values per row (the
/// unknowns' part of the argument and the two components of
/// `g_j = G_j x / rho_j`, handed to [`Projection::new`]). Kept in the slots
/// the Laplacian leaves free ([`Csr::split_spare`]), so it costs no memory
/// of its own.
#[derive(Clone, Copy)]
pub struct CoefficientCache<'a> {
    pub(super) col: &'a [u16],
    pub(super) c: &'a [f32],
    /// The products' pieces (see [`CacheFill::cuts`]).
    pub(super) cuts: crate::par::Cuts,
}

/// Where [`ProjectionParts::fill_cache`] put the rows: the first
/// `row_slots` slots, then the scratch up to `slots`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CacheFill {
    /// Slots of the rows.
    pub row_slots: usize,
    /// Slots of the rows and the scratch.
    pub slots: usize,
    /// The products' pieces, cut by the rows' slots
    /// ([`crate::par::Cuts::by_slots`]).
    pub cuts: crate::par::Cuts,
}

/// The slots of the cached row whose header is at slot `s`: `(head,
/// pairs)` with the pairs `start..end`, or `None` past the cache.
#[inline(always)]
pub(super) fn row_span(col: &[u16], s: usize) -> Option<(usize, usize, usize)> {
    let &n = col.get(s)?;
    let start = s + 2;
    Some((s, start, (start + 2 * n as usize).min(col.len())))
}

/// Scratch values per row that [`ProjectionParts::fill_cache`] reserves
/// after the rows (see [`CoefficientCache`]).
pub const SCRATCH_PER_ROW: usize = 3;

impl<const N: usize> ProjectionParts<'_, N> {
    /// Evaluates the coefficients of every needed row once into `col` and
    /// `c` (see [`CoefficientCache`]; rows that are never read are left
    /// empty) and reserves the product's scratch after them. Returns where
    /// they are, or `None` when they do not fit: then the operator
    /// evaluates the coefficients from the grid at each product, with the
    /// same result bit for bit.
    pub fn fill_cache(&self, col: &mut [u16], c: &mut [f32]) -> Option<CacheFill> {
        let cap = col.len().min(c.len());
        let (col, c) = (&mut col[..cap], &mut c[..cap]);
        let cut = crate::par::cut(self.rows);
        // The two halves of the rows, each from its first slot; rows are
        // relocatable (a header holds counts, no slot).
        let mut halves = None;
        if crate::par::splits(self.rows) {
            // On two threads, the second half into the upper half of the
            // slots, then moved down behind the first (the same slots as
            // one pass); when a half does not fit there, one pass decides.
            let mid = cap / 2;
            let (ca, cb) = col.split_at_mut(mid);
            let (va, vb) = c.split_at_mut(mid);
            let (a, b) = crate::par::both(
                || self.fill_rows(0..cut, ca, va),
                || self.fill_rows(cut..self.rows, cb, vb),
            );
            if let (Some(a), Some(b)) = (a, b) {
                col.copy_within(mid..mid + b, a);
                c.copy_within(mid..mid + b, a);
                halves = Some((a, b));
            }
        }
        let (a, b) = match halves {
            Some(h) => h,
            None => {
                let a = self.fill_rows(0..cut, col, c)?;
                (
                    a,
                    self.fill_rows(cut..self.rows, &mut col[a..], &mut c[a..])?,
                )
            }
        };
        let s = a + b;
        let total = s + SCRATCH_PER_ROW * self.rows;
        if total > cap {
            return None;
        }
        let col = &*col;
        let cuts = crate::par::Cuts::by_slots(self.rows, s, |h| h + 2 + 2 * col[h] as usize);
        Some(CacheFill {
            row_slots: s,
            slots: total,
            cuts,
        })
    }

    /// The cached rows `rows` into `col` and `c` from their first slot (see
    /// [`Self::fill_cache`]): the slots they take, or `None` when they do
    /// not fit.
    fn fill_rows(&self, rows: Range<usize>, col: &mut [u16], c: &mut [f32]) -> Option<usize> {
        let cap = col.len().min(c.len());
        let (x, y) = (self.particles.x, self.particles.y);
        let mut s = 0usize;
        for j in rows {
            if s + 2 > cap {
                return None;
            }
            let head = s;
            s += 2;
            let (mut bx, mut by) = (0.0f32, 0.0f32);
            if self.needed(j) {
                let (xj, yj) = (x[j], y[j]);
                let mut full = false;
                // `r_k - r_j` as the grid computes it: the same bits as
                // [`Self::coefficients`].
                self.scalars(j, |k, ck| {
                    if s + 2 <= cap {
                        let (cx, cy) = (ck * (x[k] - xj), ck * (y[k] - yj));
                        bx += cx;
                        by += cy;
                        col[s] = k as u16;
                        c[s] = cx;
                        c[s + 1] = cy;
                        s += 2;
                    } else {
                        full = true;
                    }
                });
                if full {
                    return None;
                }
            }
            let n = (s - head - 2) / 2;
            col[head] = n as u16;
            c[head] = bx;
            col[head + 1] = 0;
            c[head + 1] = by;
            // The pairs by neighbour index (insertion sort on a local copy of
            // the keys: a row has about a dozen, already nearly in order). A
            // row beyond the buffer leaves the cache off (same bits).
            let pairs = head + 2;
            const LOCAL: usize = 64;
            if n > LOCAL {
                return None;
            }
            let (mut keys, mut perm) = ([0u16; LOCAL], [0u16; LOCAL]);
            let mut below = 0usize;
            for r in 0..n {
                let kr = col[pairs + 2 * r];
                keys[r] = kr;
                below += usize::from((kr as usize) < j);
                let mut t = r;
                while t > 0 && keys[perm[t - 1] as usize] > kr {
                    perm[t] = perm[t - 1];
                    t -= 1;
                }
                perm[t] = r as u16;
            }
            for r in 0..n {
                col[pairs + 2 * r + 1] = perm[r];
            }
            // How many neighbours have a smaller index than j.
            col[head + 1] = below as u16;
        }
        Some(s)
    }

    /// Attaches the rows filled by [`ProjectionParts::fill_cache`] (`c`
    /// from its first slot; the scratch after the rows goes to
    /// [`Projection::new`]).
    pub fn with_cache<'b>(
        self,
        col: &'b [u16],
        c: &'b [f32],
        fill: CacheFill,
    ) -> ProjectionParts<'b, N>
    where
        Self: 'b,
    {
        let row_slots = fill.row_slots.min(col.len()).min(c.len());
        ProjectionParts {
            cache: Some(CoefficientCache {
                col: &col[..row_slots],
                c: &c[..row_slots],
                cuts: fill.cuts,
            }),
            ..self
        }
    }
}
