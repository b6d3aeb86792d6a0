//! The PPE matrix in compressed rows ([`Csr`]): assembled once per step,
//! read by the product and by the Gauss-Seidel sweep.

use super::*;
use core::ops::Range;

/// Sparse matrix in compressed-row form with a separate diagonal, for up to
/// `N` rows and `M` entry slots. Column indices are `u16`, which limits `N`
/// to 65 536.
///
/// Rows are stored one after the other in the slots, each as a header
/// (column = the row's entry count, value = [`Csr::rem`]'s `c_i`), its
/// off-diagonal entries, and a trailer (column = the entry count again) that
/// lets the backward sweep walk the rows in reverse. So a matrix needs
/// `entries + 2 rows` slots, and the per-row bookkeeping costs nothing when
/// `M = 0` (the matrix-free mode keeps only the diagonal).
pub struct Csr<const N: usize, const M: usize> {
    /// Rows closed so far (see [`Csr::end_row`]).
    rows: usize,
    /// Slots in use (entries, headers and trailers).
    used: usize,
    /// Slot of the header of the row being built; the row has taken it once
    /// `used > head`.
    head: usize,
    /// The products' pieces, cut by the rows' slots ([`crate::par::Cuts`]);
    /// found once a build is done.
    cuts: Option<crate::par::Cuts>,
    /// Diagonal `A_ii`.
    diag: [f32; N],
    /// Column of each entry (entry count in headers and trailers).
    col: [u16; M],
    /// Weight `a_ij > 0` of each entry (`A_ij = -a_ij`); `c_i` in headers.
    val: [f32; M],
}

/// The stored rows of a [`Csr`] in order: `(c_i, columns, weights)`.
struct Rows<'a> {
    a: CsrRef<'a>,
    /// Next row.
    i: usize,
    /// Slot of its header.
    s: usize,
}

impl<'a> Iterator for Rows<'a> {
    type Item = (f32, &'a [u16], &'a [f32]);
    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        let a = self.a;
        if self.i >= a.rows {
            return None;
        }
        self.i += 1;
        if !a.stored {
            // Only the diagonal is kept: `c_i = A_ii`, no entries.
            return Some((a.diag[self.i - 1], &[], &[]));
        }
        let (s, len) = (self.s, a.col[self.s] as usize);
        self.s += len + 2;
        Some((
            a.val[s],
            &a.col[s + 1..s + 1 + len],
            &a.val[s + 1..s + 1 + len],
        ))
    }
}

/// A [`Csr`]'s closed rows, borrowed apart from its spare slots (see
/// [`Csr::split_spare`]); the same operator.
#[derive(Clone, Copy)]
pub struct CsrRef<'a> {
    rows: usize,
    stored: bool,
    /// The product's pieces (see [`crate::par::chunked`]).
    cuts: crate::par::Cuts,
    diag: &'a [f32],
    col: &'a [u16],
    val: &'a [f32],
}

impl<const N: usize, const M: usize> Csr<N, M> {
    /// Empty matrix (all zero bits).
    pub const fn new() -> Self {
        Csr {
            rows: 0,
            used: 0,
            head: 0,
            cuts: None,
            diag: [0.0; N],
            col: [0; M],
            val: [0.0; M],
        }
    }

    /// Starts an empty matrix; its rows (`_rows` of them, at most `N`) are
    /// then built in order `0, 1, ...` and counted as they are closed.
    pub fn clear(&mut self, _rows: usize) {
        self.rows = 0;
        self.used = 0;
        self.head = 0;
        self.cuts = None;
    }

    /// The products' pieces (found once per build, see
    /// [`crate::par::Cuts::by_slots`]).
    fn cuts(&self) -> crate::par::Cuts {
        if M == 0 || !crate::par::splits(self.rows) {
            return crate::par::Cuts::whole(self.rows);
        }
        if let Some(c) = self.cuts {
            return c;
        }
        let col = &self.col;
        crate::par::Cuts::by_slots(self.rows, self.used, |s| s + col[s] as usize + 2)
    }

    /// The last build's pieces: cuts for the other loops over the same
    /// particles, whose work follows their neighbours as the rows' does
    /// (they move no bit, see [`crate::par::chunked`]); even pieces of
    /// `rows` rows before the first build and when the rows are not stored
    /// (`M = 0`: the matrix-free mode still splits its pair loops).
    pub fn work_cuts(&self, rows: usize) -> crate::par::Cuts {
        match self.cuts {
            Some(c) if c.middle().is_some() => c,
            _ => crate::par::Cuts::even(rows),
        }
    }

    /// Slots used so far: entries plus two per closed row.
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn slots(&self) -> usize {
        self.used
    }

    /// Off-diagonal entries of the closed rows (the slots less their two
    /// markers each).
    pub fn entries(&self) -> usize {
        if M == 0 {
            return 0;
        }
        let open = usize::from(self.used > self.head);
        self.used - open - 2 * self.rows
    }

    /// A writer that goes on from this matrix's state, over all its slots.
    #[inline(always)]
    fn writer(&mut self) -> RowWriter<'_> {
        RowWriter {
            at: RowState {
                rows: self.rows,
                used: self.used,
                head: self.head,
            },
            first: 0,
            stored: M > 0,
            capacity: M,
            col: &mut self.col,
            val: &mut self.val,
            diag: &mut self.diag,
        }
    }

    /// Keeps a writer's state (see [`Csr::writer`]).
    #[inline(always)]
    fn keep(&mut self, at: RowState) {
        self.rows = at.rows;
        self.used = at.used;
        self.head = at.head;
        self.cuts = None;
    }

    /// Appends an off-diagonal entry `A_ij = -a` to the row being built.
    #[cfg_attr(not(any(test, feature = "internals")), allow(dead_code))]
    #[inline(always)]
    pub fn push(&mut self, col: usize, a: f32) -> Result<(), Error> {
        let mut w = self.writer();
        let r = w.push(col, a);
        let at = w.at;
        self.keep(at);
        r
    }

    /// Closes row `i` (which must be the next row, `i == rows`) with
    /// diagonal `d` and unbalanced part `c = A_ii - sum_(unknown j) a_ij`.
    /// With `M = 0` only the diagonal is kept. On an error the row stays
    /// open and is not counted.
    #[cfg_attr(not(any(test, feature = "internals")), allow(dead_code))]
    #[inline(always)]
    pub fn end_row(&mut self, i: usize, d: f32, c: f32) -> Result<(), Error> {
        let mut w = self.writer();
        let r = w.end_row(i, d, c);
        let at = w.at;
        self.keep(at);
        r
    }

    /// Builds the matrix of `rows` rows anew: `f(range, writer, out)` builds
    /// the rows of `range` in order with the writer's [`RowWriter::push`]
    /// and [`RowWriter::end_row`] and writes their right-hand side into
    /// `out` (row `range.start` first).
    ///
    /// With the `parallel` feature the two halves of the rows (cut where
    /// the last build's slots were halved, `rows / 2` at the first) are
    /// built on two threads, the second half in the upper half of the slots, then
    /// moved down behind the first: the same slots, bit for bit, as one
    /// pass (rows are relocatable: a header holds a count, no slot). When
    /// a half does not fit its half of the slots, or fails, the rows are
    /// built again in one pass, which gives the serial result or error.
    pub fn build<F>(&mut self, rows: usize, out: &mut [f32], f: F) -> Result<(), Error>
    where
        F: Fn(Range<usize>, &mut RowWriter<'_>, &mut [f32]) -> Result<(), Error> + Sync,
    {
        let rows = rows.min(N).min(out.len());
        // Cut where the last build's slots were halved: a row's work here
        // is about its entries, which change little from step to step.
        let last = self.cuts.and_then(|c| c.middle());
        self.clear(rows);
        if crate::par::splits(rows) {
            let m = last.unwrap_or(crate::par::cut(rows)).min(rows);
            let mid = M / 2;
            let (ca, cb) = self.col.split_at_mut(mid);
            let (va, vb) = self.val.split_at_mut(mid);
            let (da, db) = self.diag[..rows].split_at_mut(m);
            let (oa, ob) = out[..rows].split_at_mut(m);
            let start = |first: usize| RowState {
                rows: first,
                used: 0,
                head: 0,
            };
            let mut wa = RowWriter::part(start(0), ca, va, da, M);
            let mut wb = RowWriter::part(start(m), cb, vb, db, M);
            let (ra, rb) = {
                let (wa, wb, f) = (&mut wa, &mut wb, &f);
                crate::par::both(move || f(0..m, wa, oa), move || f(m..rows, wb, ob))
            };
            let (a, b) = (wa.at, wb.at);
            if ra.is_ok() && rb.is_ok() && a.closed(m) && b.closed(rows) {
                self.col.copy_within(mid..mid + b.used, a.used);
                self.val.copy_within(mid..mid + b.used, a.used);
                self.rows = rows;
                self.used = a.used + b.used;
                self.head = self.used;
                self.cuts = Some(self.cuts());
                return Ok(());
            }
            self.clear(rows);
        }
        let mut w = self.writer();
        let r = f(0..rows, &mut w, &mut out[..rows]);
        let at = w.at;
        self.keep(at);
        self.cuts = Some(self.cuts());
        r
    }

    /// Replaces the diagonal `A_ii` of the closed rows (the preconditioner
    /// of a composite operator built around this one, see [`Projection`]).
    /// The product reads its own row data, not this diagonal, when `M > 0`.
    pub fn set_diag(&mut self, d: &[f32]) {
        let n = d.len().min(self.rows);
        self.diag[..n].copy_from_slice(&d[..n]);
    }

    /// The closed rows as an operator.
    pub fn view(&self) -> CsrRef<'_> {
        let used = if M == 0 { 0 } else { self.used };
        CsrRef {
            rows: self.rows,
            stored: M > 0,
            cuts: self.cuts(),
            diag: &self.diag[..self.rows],
            col: &self.col[..used],
            val: &self.val[..used],
        }
    }

    /// The closed rows as an operator, and the slots past them (free until
    /// the next [`Csr::clear`]: scratch for the projection's coefficients,
    /// [`ProjectionParts::fill_cache`], and the coarse level, [`crate::coarse`]).
    pub fn split_spare(&mut self) -> (CsrRef<'_>, &mut [u16], &mut [f32]) {
        let used = if M == 0 { 0 } else { self.used.min(M) };
        let cuts = self.cuts();
        let (col, col_spare) = self.col.split_at_mut(used);
        let (val, val_spare) = self.val.split_at_mut(used);
        (
            CsrRef {
                rows: self.rows,
                stored: M > 0,
                cuts,
                diag: &self.diag[..self.rows],
                col,
                val,
            },
            col_spare,
            val_spare,
        )
    }

    /// `c_i` of row `i` (`A_ii` itself when `M = 0`): a walk over the
    /// headers, for inspection, not for the solvers.
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn rem(&self, i: usize) -> Option<f32> {
        self.view().rows_iter().nth(i).map(|(c, _, _)| c)
    }

    /// `y = A x`.
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn mul(&self, x: &[f32], y: &mut [f32]) {
        self.view().mul(x, y)
    }
}

impl<'a> CsrRef<'a> {
    /// The stored rows in order.
    fn rows_iter(&self) -> Rows<'a> {
        Rows {
            a: *self,
            i: 0,
            s: 0,
        }
    }

    /// `y = A x`, its rows in pieces taken in turn by two threads with the
    /// `parallel` feature (the same bits, see [`crate::par::chunked`]).
    pub fn mul(&self, x: &[f32], y: &mut [f32]) {
        let n = self.rows.min(y.len());
        crate::par::chunked(&mut y[..n], &self.cuts, |rows, slot, out| {
            self.mul_rows(x, out, rows.start, slot);
        });
    }

    /// Rows `first ..` of `y = A x` into `out` (one per row), the first
    /// row's header at slot `slot`.
    #[inline]
    fn mul_rows(&self, x: &[f32], out: &mut [f32], first: usize, slot: usize) {
        let rows = Rows {
            a: *self,
            i: first,
            s: slot,
        };
        for (o, ((rem, cols, vals), yi)) in rows.zip(out.iter_mut()).enumerate() {
            let xi = x[first + o];
            *yi = rem * xi + row_sum(x, xi, cols, vals);
        }
    }
}

/// One row's off-diagonal sum `sum_j a_ij (x_i - x_j)` in its fixed order
/// (that of [`super::ordered_sums`]): entry `k` of the row's full groups of
/// four goes to partial sum `a[k % 4]`, the last `len % 4` entries to `a[0]`, and the sum is `(a0 +
/// a1) + (a2 + a3)`. Four partial sums, so that the adds of one row do not
/// wait on each other (one running sum is bound by the add's latency); the
/// groups as `chunks_exact` let the compiler drop the per-entry bounds
/// checks of `cols` and `vals` (1.5-2x on the plate's product, same bits).
#[inline(always)]
fn row_sum(x: &[f32], xi: f32, cols: &[u16], vals: &[f32]) -> f32 {
    let mut a = [0.0f32; 4];
    let (c4, v4) = (cols.chunks_exact(4), vals.chunks_exact(4));
    let (ct, vt) = (c4.remainder(), v4.remainder());
    for (c, v) in c4.zip(v4) {
        for l in 0..4 {
            a[l] += v[l] * (xi - x[c[l] as usize]);
        }
    }
    for (c, v) in ct.iter().zip(vt) {
        a[0] += v * (xi - x[*c as usize]);
    }
    (a[0] + a[1]) + (a[2] + a[3])
}

impl<const N: usize, const M: usize> Operator for Csr<N, M> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn diag(&self) -> &[f32] {
        &self.diag[..self.rows]
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        self.view().mul(x, y)
    }
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
        self.view().jacobi_sweep(b, x, out)
    }
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        self.view().sgs(r, z)
    }
    fn coarse_lister(&self) -> Option<&dyn CoarseEntries> {
        Some(self)
    }
}

impl<const N: usize, const M: usize> CoarseEntries for Csr<N, M> {
    fn list(&self, agg: &[u16], rows: Range<usize>, add: CoarseAdd<'_>) -> bool {
        self.view().galerkin(agg, rows, add)
    }
}

impl CsrRef<'_> {
    /// [`CoarseEntries::list`] of the stored rows, for the coarse rows
    /// `coarse_rows`: row `i` is
    /// `c_i x_i + sum_j a_ij (x_i - x_j)`, so a pair inside one aggregate
    /// adds exactly nothing (summing `+a` and `-a` instead would lose the
    /// small coarse entries to the cancellation of large ones in f32).
    fn galerkin(&self, agg: &[u16], coarse_rows: Range<usize>, add: CoarseAdd<'_>) -> bool {
        if !self.stored {
            return false;
        }
        for (i, (rem, cols, vals)) in self.rows_iter().enumerate() {
            let Some(&ai) = agg.get(i) else {
                break;
            };
            // A row adds only to its own aggregate's coarse row.
            if ai == u16::MAX || !coarse_rows.contains(&(ai as usize)) {
                continue;
            }
            let ai = ai as usize;
            // The row's couplings summed per aggregate first (a row reaches
            // at most nine), then handed on: one call per aggregate.
            let mut diag = rem;
            let mut off = [(0u16, 0.0f32); 9];
            let mut no = 0usize;
            for (&j, &a) in cols.iter().zip(vals) {
                match agg.get(j as usize) {
                    Some(&aj) if aj as usize == ai => {}
                    Some(&aj) if aj != u16::MAX => {
                        diag += a;
                        match off[..no].iter_mut().find(|o| o.0 == aj) {
                            Some(o) => o.1 -= a,
                            None if no < 9 => {
                                off[no] = (aj, -a);
                                no += 1;
                            }
                            None => add(ai, aj as usize, -a),
                        }
                    }
                    _ => diag += a,
                }
            }
            add(ai, ai, diag);
            for &(aj, v) in &off[..no] {
                add(ai, aj as usize, v);
            }
        }
        true
    }
}

impl Operator for CsrRef<'_> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn diag(&self) -> &[f32] {
        self.diag
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        self.mul(x, y)
    }
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
        for (i, (_, cols, vals)) in self.rows_iter().enumerate() {
            let mut acc = 0.0f32;
            for (c, v) in cols.iter().zip(vals) {
                acc += v * x[*c as usize];
            }
            out[i] = (b[i] + acc) / self.diag[i];
        }
    }
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        // Forward: (D - L) t = r.
        for (i, (_, cols, vals)) in self.rows_iter().enumerate() {
            let mut acc = 0.0f32;
            for (c, v) in cols.iter().zip(vals) {
                let c = *c as usize;
                if c < i {
                    acc += v * z[c];
                }
            }
            z[i] = (r[i] + acc) / self.diag[i];
        }
        // Backward: (D - U) z = D t, walking the rows back by their trailers.
        let mut e = self.col.len();
        let mut i = self.rows;
        while i > 0 {
            i -= 1;
            let mut acc = 0.0f32;
            if self.stored {
                let len = self.col[e - 1] as usize;
                let s = e - 2 - len;
                for (c, v) in self.col[s + 1..s + 1 + len]
                    .iter()
                    .zip(&self.val[s + 1..s + 1 + len])
                {
                    let c = *c as usize;
                    if c > i {
                        acc += v * z[c];
                    }
                }
                e = s;
            }
            z[i] += acc / self.diag[i];
        }
    }
    fn coarse_lister(&self) -> Option<&dyn CoarseEntries> {
        Some(self)
    }
}

impl CoarseEntries for CsrRef<'_> {
    fn list(&self, agg: &[u16], rows: Range<usize>, add: CoarseAdd<'_>) -> bool {
        self.galerkin(agg, rows, add)
    }
}

impl<const N: usize, const M: usize> Default for Csr<N, M> {
    fn default() -> Self {
        Self::new()
    }
}
