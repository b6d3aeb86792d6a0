//! The pressure Poisson equation (9) as a sparse linear system, and the
//! f32 solvers behind one interface ([`LinearSolver`]): [`Jacobi`], [`Pcg`]
//! (conjugate gradients with a diagonal preconditioner) and [`PcgSgs`]
//! (with a symmetric Gauss-Seidel preconditioner).
//!
//! The system is `A P = b` with, for each unknown particle `i`,
//! `A_ii = sum_j a_ij + alpha/dt^2`, `A_ij = -a_ij` (for unknown `j`),
//! `b_i = gamma/dt^2 (n*_i - n0)/n0` and
//! `a_ij = 2d/(lambda n0) w(r_ij) / rho_ij`, i.e. eq. (9) divided by the
//! density so that bodies of another density enter through the pair density
//! `rho_ij = (rho_i + rho_j)/2` (see the solver docs). `A` is symmetric and
//! diagonally dominant. Rows of particles that are not unknowns hold `1` on
//! the diagonal and `b = 0`.
//!
//! The product is evaluated as `(A x)_i = c_i x_i + sum_j a_ij (x_i - x_j)`,
//! with `c_i = A_ii - sum_(unknown j) a_ij` (the compressibility and the
//! Dirichlet neighbours): for a smooth pressure field the differences are
//! small and exact, which avoids the cancellation of `A_ii x_i - sum a_ij x_j`
//! and lets the f32 solve reach tighter residuals.

use crate::config::LinearSolverKind;
use crate::error::{Error, Param};
use crate::grid::Grid;
use crate::kernel::{weight, R_MIN_FRACTION};
use crate::math::sqrtf;
use crate::particles::{Kind, ACTIVE, UNKNOWN};
use crate::MAX_BODIES;

/// The density each particle carries in the PPE (9) and the correction
/// (10): the water's for fluid, wall and dummy particles, its body's
/// ([`crate::rigid::Body::density`]) for a rigid one. The one home of that
/// rule: the assembly, the matrix-free and projection operators and the
/// collision model read it here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Densities {
    /// Water density (kg/m^3).
    pub rho: f32,
    /// Density of each body (kg/m^3).
    pub body: [f32; MAX_BODIES],
}

impl Densities {
    /// The density of a particle of `kind` and body index `body`.
    #[inline(always)]
    pub fn of(&self, kind: Kind, body: u8) -> f32 {
        if kind == Kind::Rigid {
            self.body[body as usize]
        } else {
            self.rho
        }
    }
}

/// The coefficient of pair `(i, j)` at squared distance `r2` in the
/// Laplacian of the PPE, eq. (9) with (6): `a_ij = (2d / (lambda n0))
/// w(r_ij) * 2 / (rho_i + rho_j)`, `coef` = `2d / (lambda n0)` and `re` the
/// Laplacian radius. The one home of the pair stencil: the assembled matrix
/// ([`crate::Solver`]'s assembly) and [`MatrixFree`] both call it, so they
/// give the same bits.
#[inline(always)]
pub fn pair_coefficient(coef: f32, r2: f32, re: f32, rho_i: f32, rho_j: f32) -> f32 {
    let w = weight(sqrtf(r2), re);
    coef * w * 2.0 / (rho_i + rho_j)
}

/// A linear operator `A` of the PPE, as the solvers see it. Rows are
/// visited in order (the assembled matrix is stored row after row).
pub trait Operator {
    /// Rows in use.
    fn rows(&self) -> usize;
    /// The diagonal `A_ii` (the preconditioner).
    fn diag(&self) -> &[f32];
    /// `y = A x`.
    fn apply(&self, x: &[f32], y: &mut [f32]);
    /// One Jacobi sweep: `out_i = (b_i + sum_j a_ij x_j) / A_ii` for every
    /// row (`A_ij = -a_ij`).
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]);
    /// The symmetric Gauss-Seidel preconditioner `z = M^-1 r`,
    /// `M = (D - L) D^-1 (D - U)`: a forward sweep
    /// `z_i = (r_i + sum_(j<i) a_ij z_j) / A_ii`, then a backward one
    /// `z_i += (sum_(j>i) a_ij z_j) / A_ii`.
    fn sgs(&self, r: &[f32], z: &mut [f32]);
}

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
            diag: [0.0; N],
            col: [0; M],
            val: [0.0; M],
        }
    }

    /// Starts an empty matrix; rows are then built in order `0, 1, ...`.
    pub fn clear(&mut self, _rows: usize) {
        self.rows = 0;
        self.used = 0;
        self.head = 0;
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

    /// Takes the next slot, or says the capacity is exhausted.
    #[inline(always)]
    fn take(&mut self) -> Result<usize, Error> {
        if self.used >= M {
            return Err(Error::CapacityExceeded {
                what: "matrix entries",
                capacity: M,
            });
        }
        self.used += 1;
        Ok(self.used - 1)
    }

    /// Reserves the header of the row being built, once.
    #[inline(always)]
    fn open_row(&mut self) -> Result<(), Error> {
        if self.used == self.head {
            self.take()?;
        }
        Ok(())
    }

    /// Appends an off-diagonal entry `A_ij = -a` to the row being built.
    #[inline(always)]
    pub fn push(&mut self, col: usize, a: f32) -> Result<(), Error> {
        self.open_row()?;
        let k = self.take()?;
        self.col[k] = col as u16;
        self.val[k] = a;
        Ok(())
    }

    /// Closes row `i` (which must be the next row, `i == rows`) with
    /// diagonal `d` and unbalanced part `c = A_ii - sum_(unknown j) a_ij`.
    /// With `M = 0` only the diagonal is kept. On an error the row stays
    /// open and is not counted.
    #[inline(always)]
    pub fn end_row(&mut self, i: usize, d: f32, c: f32) -> Result<(), Error> {
        if i != self.rows || i >= N {
            return Err(Error::InvalidParameter {
                name: Param::Row,
                reason: "rows must be closed in order 0, 1, ... within the capacity",
            });
        }
        if M > 0 {
            self.open_row()?;
            let len = (self.used - self.head - 1) as u16;
            let t = self.take()?;
            self.col[self.head] = len;
            self.val[self.head] = c;
            // The trailer's value is not read.
            self.col[t] = len;
            self.head = self.used;
        }
        self.diag[i] = d;
        self.rows += 1;
        Ok(())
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
        let (col, col_spare) = self.col.split_at_mut(used);
        let (val, val_spare) = self.val.split_at_mut(used);
        (
            CsrRef {
                rows: self.rows,
                stored: M > 0,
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

    /// `y = A x`.
    pub fn mul(&self, x: &[f32], y: &mut [f32]) {
        for (i, (rem, cols, vals)) in self.rows_iter().enumerate() {
            let xi = x[i];
            // Four partial sums in a fixed order: the adds of one row do not
            // wait on each other (a single running sum is latency-bound).
            let (mut a0, mut a1, mut a2, mut a3) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
            let mut k = 0;
            while k + 4 <= cols.len() {
                a0 += vals[k] * (xi - x[cols[k] as usize]);
                a1 += vals[k + 1] * (xi - x[cols[k + 1] as usize]);
                a2 += vals[k + 2] * (xi - x[cols[k + 2] as usize]);
                a3 += vals[k + 3] * (xi - x[cols[k + 3] as usize]);
                k += 4;
            }
            while k < cols.len() {
                a0 += vals[k] * (xi - x[cols[k] as usize]);
                k += 1;
            }
            y[i] = rem * xi + ((a0 + a1) + (a2 + a3));
        }
    }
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
}

/// The PPE operator recomputed from the particle positions at every product
/// (the matrix-free mode, chosen by a matrix capacity `M = 0`): no matrix
/// storage, at the price of a neighbour search and a kernel evaluation per
/// pair and product. Same pair weights as the assembled matrix.
pub struct MatrixFree<'a, const N: usize> {
    /// Neighbour grid of this step.
    pub grid: &'a Grid<N>,
    /// Positions.
    pub x: &'a [f32],
    /// Positions.
    pub y: &'a [f32],
    /// Particle flags ([`ACTIVE`], [`UNKNOWN`]).
    pub flags: &'a [u8],
    /// Particle kinds.
    pub kind: &'a [Kind],
    /// Body index of rigid particles.
    pub body: &'a [u8],
    /// The density of each particle in the PPE.
    pub densities: Densities,
    /// Laplacian radius (m).
    pub re: f32,
    /// `2d/(lambda n0)` (1/m^2).
    pub coef: f32,
    /// `alpha / dt^2`.
    pub comp: f32,
    /// The diagonal, filled by the assembly.
    pub diag: &'a [f32],
    /// Rows in use.
    pub rows: usize,
}

impl<const N: usize> MatrixFree<'_, N> {
    #[inline(always)]
    fn rho_of(&self, j: usize) -> f32 {
        self.densities.of(self.kind[j], self.body[j])
    }

    /// Calls `f(j, a_ij)` for every PPE neighbour `j` of row `i`.
    #[inline(always)]
    fn pairs(&self, i: usize, mut f: impl FnMut(usize, f32)) {
        let rho_i = self.rho_of(i);
        let (x, y, flags, kind) = (self.x, self.y, self.flags, self.kind);
        self.grid
            .for_each_neighbour(x, y, i, self.re, |j, _, _, r2| {
                if flags[j] & ACTIVE == 0 || !kind[j].in_pressure_terms() {
                    return;
                }
                f(
                    j,
                    pair_coefficient(self.coef, r2, self.re, rho_i, self.rho_of(j)),
                );
            });
    }
}

impl<const N: usize> MatrixFree<'_, N> {
    /// `sum_j a_ij x_j` over row `i`'s unknown neighbours.
    fn off_row(&self, i: usize, x: &[f32]) -> f32 {
        if self.flags[i] & UNKNOWN == 0 {
            return 0.0;
        }
        let mut acc = 0.0f32;
        self.pairs(i, |j, a| {
            if self.flags[j] & UNKNOWN != 0 {
                acc += a * x[j];
            }
        });
        acc
    }
    /// The same sum restricted to `j < i` (`lower`) or `j > i`.
    fn off_row_part(&self, i: usize, x: &[f32], lower: bool) -> f32 {
        if self.flags[i] & UNKNOWN == 0 {
            return 0.0;
        }
        let mut acc = 0.0f32;
        self.pairs(i, |j, a| {
            if self.flags[j] & UNKNOWN != 0 && (j < i) == lower {
                acc += a * x[j];
            }
        });
        acc
    }
}

impl<const N: usize> Operator for MatrixFree<'_, N> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn diag(&self) -> &[f32] {
        &self.diag[..self.rows]
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        for i in 0..self.rows {
            if self.flags[i] & UNKNOWN == 0 {
                y[i] = self.diag[i] * x[i];
                continue;
            }
            let xi = x[i];
            let mut acc = 0.0f32;
            self.pairs(i, |j, a| {
                let xj = if self.flags[j] & UNKNOWN != 0 {
                    x[j]
                } else {
                    0.0
                };
                acc += a * (xi - xj);
            });
            y[i] = self.comp * xi + acc;
        }
    }
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
        for i in 0..self.rows {
            out[i] = (b[i] + self.off_row(i, x)) / self.diag[i];
        }
    }
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        let n = self.rows;
        for i in 0..n {
            z[i] = (r[i] + self.off_row_part(i, z, true)) / self.diag[i];
        }
        let mut i = n;
        while i > 0 {
            i -= 1;
            z[i] += self.off_row_part(i, z, false) / self.diag[i];
        }
    }
}

/// What the projection operator needs of the particles: the neighbour
/// rule, the kernel and the densities of the divergence `D` and the
/// pairwise gradient `G = -D^T` at the small radius.
pub struct ProjectionParts<'a, const N: usize> {
    /// Neighbour grid of this step.
    pub grid: &'a Grid<N>,
    /// Positions.
    pub x: &'a [f32],
    /// Positions.
    pub y: &'a [f32],
    /// Particle flags ([`ACTIVE`], [`UNKNOWN`]).
    pub flags: &'a [u8],
    /// Particle kinds.
    pub kind: &'a [Kind],
    /// Body index of rigid particles.
    pub body: &'a [u8],
    /// The density of each particle in the PPE.
    pub densities: Densities,
    /// Whether each body is free (moved by the pressure).
    pub free: [bool; MAX_BODIES],
    /// Small radius (m).
    pub re: f32,
    /// `d / n0` of the small radius.
    pub c0: f32,
    /// Rows in use.
    pub rows: usize,
    /// The coefficients of this step, if [`ProjectionParts::fill_cache`]
    /// had room for them (the same numbers as the grid's, see there).
    pub cache: Option<CoefficientCache<'a>>,
}

/// The scalars `(d/n0) w / r^2` of [`ProjectionParts`]'s coefficients, one
/// row per particle in order: a header slot (column = the row's count),
/// then `(k, c)` per neighbour in the grid's order. Kept in the slots the
/// Laplacian leaves free ([`Csr::split_spare`]), so it costs no memory of its own.
#[derive(Clone, Copy)]
pub struct CoefficientCache<'a> {
    col: &'a [u16],
    c: &'a [f32],
}

impl<const N: usize> ProjectionParts<'_, N> {
    /// Whether particle `j` is moved by the pressure (fluid, free bodies).
    #[inline(always)]
    fn moving(&self, j: usize) -> bool {
        match self.kind[j] {
            Kind::Fluid => true,
            Kind::Rigid => self.free[self.body[j] as usize],
            _ => false,
        }
    }

    #[inline(always)]
    fn rho_of(&self, j: usize) -> f32 {
        self.densities.of(self.kind[j], self.body[j])
    }

    /// Calls `f(k, c)` with the scalar `c = (d/n0) w / r^2` of every
    /// neighbour `k` of `j` (active, not a dummy), in the grid's order.
    #[inline(always)]
    fn scalars(&self, j: usize, mut f: impl FnMut(usize, f32)) {
        let re = self.re;
        let r2min = (re * R_MIN_FRACTION) * (re * R_MIN_FRACTION);
        let (flags, kind) = (self.flags, self.kind);
        self.grid
            .for_each_neighbour(self.x, self.y, j, re, |k, _, _, r2| {
                if flags[k] & ACTIVE == 0 || !kind[k].in_pressure_terms() {
                    return;
                }
                let r2c = if r2 < r2min { r2min } else { r2 };
                f(k, self.c0 * weight(sqrtf(r2), re) / r2c);
            });
    }

    /// Calls `f(k, cx, cy)` with `c_jk = (d/n0) w (r_k - r_j) / r^2` for
    /// every neighbour `k` of `j` (active, not a dummy), in the grid's order:
    /// the coefficients of the divergence and gradient models (4).
    #[inline(always)]
    fn coefficients(&self, j: usize, mut f: impl FnMut(usize, f32, f32)) {
        let (x, y) = (self.x, self.y);
        let (xj, yj) = (x[j], y[j]);
        // `r_k - r_j` as the grid computes it, so that the cached rows give
        // the same bits.
        self.scalars(j, |k, c| f(k, c * (x[k] - xj), c * (y[k] - yj)));
    }

    /// Whether row `j`'s coefficients are ever read: by the product (active
    /// particles that the pressure moves) or by the diagonal (unknowns).
    #[inline(always)]
    fn needed(&self, j: usize) -> bool {
        let f = self.flags[j];
        (f & ACTIVE != 0 && self.moving(j)) || f & UNKNOWN != 0
    }

    /// Evaluates the coefficients of every needed row once into `col` and
    /// `c` (see [`CoefficientCache`]; rows that are never read are left
    /// empty). Returns the number of slots used, or `None` when they do not
    /// fit: then the operator evaluates them from the grid at each product,
    /// with the same result bit for bit.
    pub fn fill_cache(&self, col: &mut [u16], c: &mut [f32]) -> Option<usize> {
        let cap = col.len().min(c.len());
        let mut s = 0usize;
        for j in 0..self.rows {
            if s >= cap {
                return None;
            }
            let head = s;
            s += 1;
            if self.needed(j) {
                let mut full = false;
                self.scalars(j, |k, ck| {
                    if s < cap {
                        col[s] = k as u16;
                        c[s] = ck;
                        s += 1;
                    } else {
                        full = true;
                    }
                });
                if full {
                    return None;
                }
            }
            col[head] = (s - head - 1) as u16;
        }
        Some(s)
    }

    /// Attaches the rows filled by [`ProjectionParts::fill_cache`] (their
    /// first `slots` slots).
    pub fn with_cache<'b>(
        self,
        col: &'b [u16],
        c: &'b [f32],
        slots: usize,
    ) -> ProjectionParts<'b, N>
    where
        Self: 'b,
    {
        let slots = slots.min(col.len()).min(c.len());
        ProjectionParts {
            cache: Some(CoefficientCache {
                col: &col[..slots],
                c: &c[..slots],
            }),
            ..self
        }
    }

    /// Row `j` of the coefficients, as [`Self::coefficients`], read from
    /// the cache at `*cursor` (and the cursor moved past it) when there is
    /// one. Rows must be walked in order, each once per walk.
    #[inline(always)]
    fn row(&self, j: usize, cursor: &mut usize, mut f: impl FnMut(usize, f32, f32)) {
        match self.cache {
            Some(cache) => {
                let Some(&n) = cache.col.get(*cursor) else {
                    return;
                };
                let start = *cursor + 1;
                let end = (start + n as usize).min(cache.col.len());
                *cursor = end;
                let (x, y) = (self.x, self.y);
                let (xj, yj) = (x[j], y[j]);
                for (&k, &c) in cache.col[start..end].iter().zip(&cache.c[start..end]) {
                    let k = k as usize;
                    f(k, c * (x[k] - xj), c * (y[k] - yj));
                }
            }
            None => self.coefficients(j, f),
        }
    }

    /// Moves `cursor` past row `j` without reading it.
    #[inline(always)]
    fn skip(&self, cursor: &mut usize) {
        if let Some(cache) = self.cache {
            if let Some(&n) = cache.col.get(*cursor) {
                *cursor += 1 + n as usize;
            }
        }
    }

    /// `(D M^-1 D^T)_ii = [i moves] |B_i|^2 / rho_i + sum_j [j moves]
    /// |c_ij|^2 / rho_j`, with `B_i = sum_j c_ij` (from the grid).
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn k_diag(&self, i: usize) -> f32 {
        let mut cursor = 0;
        self.k_diag_row(i, &mut cursor, false)
    }

    /// The diagonal of [`Self::k_diag`] for every row, into `out` (`1` off the unknowns):
    /// `(1 - e) (K_ii + comp) + e lap_ii`.
    pub fn blended_diag(&self, blend: f32, comp: f32, lap: &[f32], out: &mut [f32]) {
        let mut cursor = 0;
        let n = self.rows.min(out.len()).min(lap.len());
        for i in 0..n {
            out[i] = if self.flags[i] & UNKNOWN != 0 {
                (1.0 - blend) * (self.k_diag_row(i, &mut cursor, true) + comp) + blend * lap[i]
            } else {
                self.skip(&mut cursor);
                1.0
            };
        }
    }

    #[inline(always)]
    fn k_diag_row(&self, i: usize, cursor: &mut usize, cached: bool) -> f32 {
        let (mut bx, mut by, mut s) = (0.0f32, 0.0f32, 0.0f32);
        let mut add = |j: usize, cx: f32, cy: f32| {
            bx += cx;
            by += cy;
            if self.moving(j) {
                s += (cx * cx + cy * cy) / self.rho_of(j);
            }
        };
        if cached {
            self.row(i, cursor, &mut add);
        } else {
            self.coefficients(i, &mut add);
        }
        if self.moving(i) {
            s += (bx * bx + by * by) / self.rho_of(i);
        }
        s
    }
}

/// Neighbours of one particle whose projection coefficients are kept
/// between the gather and the scatter of [`Projection`]'s product (at the
/// paper's 2.1 `l0` a lattice has 12; a crowd at impact a few more).
const SCATTER_BUFFER: usize = 40;

/// The projection operator of [`crate::config::PpeOperator::Projection`]:
/// `A = (1 - e) (K + alpha/dt^2) + e A_L`, with `K = D M^-1 D^T`, `A_L` the
/// Laplacian operator (6) (with its compressibility and Dirichlet rows)
/// and `e` the blend.
///
/// `D_i u = sum_j c_ij . (u_j - u_i)` is the velocity divergence of the
/// source and `G_j P = sum_k c_jk (P_j + P_k)` the pairwise gradient, with
/// `P = 0` off the unknowns; then `sum_i P_i D_i u = -sum_j u_j . G_j P`
/// exactly (`c_ij = -c_ji`), so `G = -D^T`. The correction
/// `u' = -(dt/rho) G P` with `K P = -D u*/dt` makes `D u^{n+1} = 0` and
/// changes the kinetic energy by `-1/2 dt^2 V |G P|^2_(M^-1)` (`V` the
/// particle volume): it can only remove energy, for any particle
/// arrangement. With the blend, the change is `-dt^2 V P.((1/2 - e) K +
/// e L')P`, still never positive for `e <= 1/2` (`L' = A_L`, positive
/// definite). `K` alone does not see a checkerboard pressure (`G` of it
/// vanishes on a lattice); the blend gives such modes the Laplacian's
/// stiffness, so they stay small.
///
/// The product is gathered by `j` and scattered to its neighbours:
/// `g_j = G_j x / rho_j` for each moving `j`, then `(K x)_j += B_j . g_j`
/// and `(K x)_i += c_ji . g_j` for each neighbour `i` (`(K x)_i =
/// sum_j c_ij . (g_i - g_j)`). No storage beyond the output vector.
pub struct Projection<'a, const N: usize, L: Operator> {
    parts: ProjectionParts<'a, N>,
    lap: &'a L,
    blend: f32,
    comp: f32,
}

impl<'a, const N: usize, L: Operator> Projection<'a, N, L> {
    /// The operator around the Laplacian `lap` (whose diagonal must hold
    /// the blended diagonal, see [`Csr::set_diag`]); `comp = alpha/dt^2`.
    pub fn new(parts: ProjectionParts<'a, N>, lap: &'a L, blend: f32, comp: f32) -> Self {
        Projection {
            parts,
            lap,
            blend,
            comp,
        }
    }
}

impl<const N: usize, L: Operator> Projection<'_, N, L> {
    /// The `K` part of the product from the cached rows: the same gather
    /// and scatter, in the same order, as the grid-evaluated one.
    fn apply_cached(&self, x: &[f32], y: &mut [f32]) {
        let pp = &self.parts;
        let k = 1.0 - self.blend;
        let flags = pp.flags;
        let unknown = |i: usize| flags[i] & UNKNOWN != 0;
        let mut cursor = 0usize;
        for j in 0..pp.rows {
            if flags[j] & ACTIVE == 0 || !pp.moving(j) {
                pp.skip(&mut cursor);
                continue;
            }
            let start = cursor;
            let xj = if unknown(j) { x[j] } else { 0.0 };
            let (mut gx, mut gy, mut bx, mut by) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
            pp.row(j, &mut cursor, |m, cx, cy| {
                let xm = if unknown(m) { x[m] } else { 0.0 };
                gx += cx * (xj + xm);
                gy += cy * (xj + xm);
                bx += cx;
                by += cy;
            });
            let s = k / pp.rho_of(j);
            let (gx, gy) = (s * gx, s * gy);
            if gx == 0.0 && gy == 0.0 {
                continue;
            }
            if unknown(j) {
                y[j] += bx * gx + by * gy;
            }
            let mut again = start;
            pp.row(j, &mut again, |i, cx, cy| {
                if unknown(i) {
                    y[i] += cx * gx + cy * gy;
                }
            });
        }
    }
}

impl<const N: usize, L: Operator> Operator for Projection<'_, N, L> {
    fn rows(&self) -> usize {
        self.parts.rows
    }
    fn diag(&self) -> &[f32] {
        self.lap.diag()
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        let pp = &self.parts;
        let n = pp.rows;
        let e = self.blend;
        let k = 1.0 - e;
        let flags = pp.flags;
        let unknown = |i: usize| flags[i] & UNKNOWN != 0;
        self.lap.apply(x, y);
        for i in 0..n {
            y[i] = if unknown(i) {
                e * y[i] + k * self.comp * x[i]
            } else {
                x[i]
            };
        }
        if k == 0.0 {
            return;
        }
        if pp.cache.is_some() {
            self.apply_cached(x, y);
            return;
        }
        for j in 0..n {
            if flags[j] & ACTIVE == 0 || !pp.moving(j) {
                continue;
            }
            let xj = if unknown(j) { x[j] } else { 0.0 };
            let (mut gx, mut gy, mut bx, mut by) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
            // The neighbours and their coefficients are kept for the
            // scatter below (one kernel evaluation per pair instead of two);
            // a crowd beyond the buffer is evaluated again, identically.
            let mut kept = [(0u32, 0.0f32, 0.0f32); SCATTER_BUFFER];
            let mut nk = 0usize;
            let mut all_kept = true;
            pp.coefficients(j, |m, cx, cy| {
                let xm = if unknown(m) { x[m] } else { 0.0 };
                gx += cx * (xj + xm);
                gy += cy * (xj + xm);
                bx += cx;
                by += cy;
                if nk < SCATTER_BUFFER {
                    kept[nk] = (m as u32, cx, cy);
                    nk += 1;
                } else {
                    all_kept = false;
                }
            });
            let s = k / pp.rho_of(j);
            let (gx, gy) = (s * gx, s * gy);
            if gx == 0.0 && gy == 0.0 {
                continue;
            }
            if unknown(j) {
                y[j] += bx * gx + by * gy;
            }
            // The coefficients seen from j are c_ji = -c_ij, so the
            // neighbour's row gets -c_ij . g_j = c_ji . g_j.
            if all_kept {
                for &(i, cx, cy) in &kept[..nk] {
                    let i = i as usize;
                    if unknown(i) {
                        y[i] += cx * gx + cy * gy;
                    }
                }
            } else {
                pp.coefficients(j, |i, cx, cy| {
                    if unknown(i) {
                        y[i] += cx * gx + cy * gy;
                    }
                });
            }
        }
    }
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
        self.apply(x, out);
        let d = self.diag();
        for i in 0..self.parts.rows {
            out[i] = x[i] + (b[i] - out[i]) / d[i];
        }
    }
    /// No sweep of this operator is available: the diagonal instead (the
    /// configuration rejects the SGS-preconditioned CG with it).
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        let d = self.diag();
        for i in 0..self.parts.rows {
            z[i] = r[i] / d[i];
        }
    }
}

impl<const N: usize, const M: usize> Default for Csr<N, M> {
    fn default() -> Self {
        Self::new()
    }
}

/// Work vectors of the solvers (also used as scratch by the step).
pub struct Work<const N: usize> {
    /// Residual.
    pub r: [f32; N],
    /// Search direction.
    pub d: [f32; N],
    /// `A d` / Jacobi's next iterate.
    pub q: [f32; N],
}

impl<const N: usize> Work<N> {
    /// Zeroed vectors.
    pub const fn new() -> Self {
        Work {
            r: [0.0; N],
            d: [0.0; N],
            q: [0.0; N],
        }
    }
}

impl<const N: usize> Default for Work<N> {
    fn default() -> Self {
        Self::new()
    }
}

/// Dot product in a fixed order: four interleaved partial sums, combined as
/// `(s0 + s1) + (s2 + s3)`. Deterministic, and more accurate in f32 than one
/// running sum.
#[inline]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (mut s0, mut s1, mut s2, mut s3) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let mut k = 0;
    while k + 4 <= n {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
        k += 4;
    }
    while k < n {
        s0 += a[k] * b[k];
        k += 1;
    }
    (s0 + s1) + (s2 + s3)
}

/// `(sum r_i^2 / d_i, sum r_i^2)` in the fixed order of [`dot`]: the
/// preconditioned and the plain residual norms of PCG in one pass.
#[inline]
pub fn dot_precond(r: &[f32], d: &[f32]) -> (f32, f32) {
    let n = r.len().min(d.len());
    let (mut s0, mut s1, mut s2, mut s3) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let (mut t0, mut t1, mut t2, mut t3) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let mut k = 0;
    while k + 4 <= n {
        let (a, b, c, e) = (
            r[k] * r[k],
            r[k + 1] * r[k + 1],
            r[k + 2] * r[k + 2],
            r[k + 3] * r[k + 3],
        );
        s0 += a / d[k];
        s1 += b / d[k + 1];
        s2 += c / d[k + 2];
        s3 += e / d[k + 3];
        t0 += a;
        t1 += b;
        t2 += c;
        t3 += e;
        k += 4;
    }
    while k < n {
        let a = r[k] * r[k];
        s0 += a / d[k];
        t0 += a;
        k += 1;
    }
    ((s0 + s1) + (s2 + s3), (t0 + t1) + (t2 + t3))
}

/// Outcome of one linear solve.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SolveReport {
    /// Iterations taken.
    pub iterations: u32,
    /// True relative residual `||b - A x|| / ||b||` at the end (0 when b = 0).
    pub residual: f32,
    /// Whether `residual <= tolerance`.
    pub converged: bool,
}

/// A solver of `A x = b` for the PPE matrix. `x` holds the initial guess
/// (warm start) on entry and the solution on exit.
pub trait LinearSolver {
    /// Solves rows `0..a.rows()`.
    fn solve<const N: usize, A: Operator>(
        a: &A,
        b: &[f32],
        x: &mut [f32],
        w: &mut Work<N>,
        tolerance: f32,
        max_iterations: u32,
    ) -> SolveReport;
}

fn true_residual<A: Operator>(a: &A, b: &[f32], x: &[f32], r: &mut [f32]) -> f32 {
    let n = a.rows();
    a.apply(x, r);
    for i in 0..n {
        r[i] = b[i] - r[i];
    }
    crate::math::sqrtf(dot(&r[..n], &r[..n]))
}

/// `|b|`, or, for `b = 0`, the exact solution `x = 0` as a finished report.
fn rhs_norm(b: &[f32], x: &mut [f32]) -> Result<f32, SolveReport> {
    let bnorm = sqrtf(dot(b, b));
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return Err(SolveReport {
            iterations: 0,
            residual: 0.0,
            converged: true,
        });
    }
    Ok(bnorm)
}

/// The restart loop of both CG variants. In f32 the recurrence's residual
/// drifts from the true one; when the recurrence claims convergence but the
/// true residual does not, CG is restarted from the true residual (at most
/// `RESTARTS` times, and only while that still halves it). `cycle(x, r,
/// res, it)` runs one CG cycle from the true residual `r` (relative norm
/// `res`), counting its iterations in `it`. The report carries the true
/// residual, not the recurrence's.
#[allow(clippy::too_many_arguments)]
fn restarted<A: Operator>(
    a: &A,
    b: &[f32],
    x: &mut [f32],
    r: &mut [f32],
    bnorm: f32,
    tolerance: f32,
    max_iterations: u32,
    mut cycle: impl FnMut(&mut [f32], &mut [f32], f32, &mut u32),
) -> SolveReport {
    const RESTARTS: u32 = 4;
    let mut it = 0;
    let mut res = true_residual(a, b, x, r) / bnorm;
    let mut restarts = 0;
    while res > tolerance && it < max_iterations {
        cycle(x, r, res, &mut it);
        let new_res = true_residual(a, b, x, r) / bnorm;
        let gained = new_res < 0.5 * res;
        res = new_res;
        restarts += 1;
        if restarts > RESTARTS || !gained {
            break;
        }
    }
    SolveReport {
        iterations: it,
        residual: res,
        converged: res <= tolerance,
    }
}

/// Jacobi iteration: `x_i <- (b_i - sum_j A_ij x_j) / A_ii`.
pub struct Jacobi;

impl LinearSolver for Jacobi {
    fn solve<const N: usize, A: Operator>(
        a: &A,
        b: &[f32],
        x: &mut [f32],
        w: &mut Work<N>,
        tolerance: f32,
        max_iterations: u32,
    ) -> SolveReport {
        let n = a.rows();
        let bnorm = match rhs_norm(&b[..n], &mut x[..n]) {
            Ok(bnorm) => bnorm,
            Err(zero) => return zero,
        };
        let mut it = 0;
        // Check the residual every few sweeps only: it costs a sweep itself.
        const CHECK: u32 = 8;
        let mut res = true_residual(a, b, x, &mut w.r) / bnorm;
        while res > tolerance && it < max_iterations {
            a.jacobi_sweep(b, x, &mut w.q);
            x[..n].copy_from_slice(&w.q[..n]);
            it += 1;
            if it % CHECK == 0 || it == max_iterations {
                let new_res = true_residual(a, b, x, &mut w.r) / bnorm;
                // Stagnation at the f32 limit: further sweeps gain nothing.
                let stalled = !(new_res < res);
                res = new_res;
                if stalled {
                    break;
                }
            }
        }
        SolveReport {
            iterations: it,
            residual: res,
            converged: res <= tolerance,
        }
    }
}

/// Conjugate gradients with the Jacobi (diagonal) preconditioner.
pub struct Pcg;

impl LinearSolver for Pcg {
    fn solve<const N: usize, A: Operator>(
        a: &A,
        b: &[f32],
        x: &mut [f32],
        w: &mut Work<N>,
        tolerance: f32,
        max_iterations: u32,
    ) -> SolveReport {
        let n = a.rows();
        let bnorm = match rhs_norm(&b[..n], &mut x[..n]) {
            Ok(bnorm) => bnorm,
            Err(zero) => return zero,
        };
        let diag = a.diag();
        let Work { r, d, q } = w;
        // The preconditioned residual `z = r / diag` is never stored: it is
        // formed where it is used.
        restarted(
            a,
            b,
            x,
            r,
            bnorm,
            tolerance,
            max_iterations,
            |x, r, _, it| {
                let (mut rz, rr) = dot_precond(&r[..n], diag);
                let mut rnorm = sqrtf(rr);
                for i in 0..n {
                    d[i] = r[i] / diag[i];
                }
                while rnorm / bnorm > tolerance && *it < max_iterations {
                    a.apply(d, q);
                    let dq = dot(&d[..n], &q[..n]);
                    if !(dq > 0.0) {
                        break; // breakdown (exact solution or loss of precision)
                    }
                    let alpha = rz / dq;
                    for i in 0..n {
                        x[i] += alpha * d[i];
                        r[i] -= alpha * q[i];
                    }
                    let (rz_new, rr) = dot_precond(&r[..n], diag);
                    let beta = rz_new / rz;
                    rz = rz_new;
                    for i in 0..n {
                        d[i] = r[i] / diag[i] + beta * d[i];
                    }
                    rnorm = sqrtf(rr);
                    *it += 1;
                }
            },
        )
    }
}

/// Conjugate gradients with the symmetric Gauss-Seidel preconditioner
/// `M = (D - L) D^-1 (D - U)` (`A = D - L - U`): a forward and a backward
/// sweep over `A` per iteration, no storage beyond [`Work`].
pub struct PcgSgs;

impl LinearSolver for PcgSgs {
    fn solve<const N: usize, A: Operator>(
        a: &A,
        b: &[f32],
        x: &mut [f32],
        w: &mut Work<N>,
        tolerance: f32,
        max_iterations: u32,
    ) -> SolveReport {
        pcg_with(a, b, x, w, tolerance, max_iterations, |r, z| a.sgs(r, z))
    }
}

/// Conjugate gradients with the preconditioner `pre(r, z)` (`z = M^-1 r`,
/// `M` symmetric positive definite), e.g. [`crate::coarse::Coarse`].
pub fn pcg_with<const N: usize, A: Operator>(
    a: &A,
    b: &[f32],
    x: &mut [f32],
    w: &mut Work<N>,
    tolerance: f32,
    max_iterations: u32,
    mut pre: impl FnMut(&[f32], &mut [f32]),
) -> SolveReport {
    let n = a.rows();
    let bnorm = match rhs_norm(&b[..n], &mut x[..n]) {
        Ok(bnorm) => bnorm,
        Err(zero) => return zero,
    };
    let Work { r, d, q } = w;
    restarted(
        a,
        b,
        x,
        r,
        bnorm,
        tolerance,
        max_iterations,
        |x, r, res, it| {
            // z lives in q between the preconditioner and the next product.
            pre(&r[..n], &mut q[..n]);
            d[..n].copy_from_slice(&q[..n]);
            let mut rz = dot(&r[..n], &q[..n]);
            let mut rnorm = res * bnorm;
            while rnorm / bnorm > tolerance && *it < max_iterations {
                a.apply(d, q);
                let dq = dot(&d[..n], &q[..n]);
                if !(dq > 0.0) {
                    break;
                }
                let alpha = rz / dq;
                for i in 0..n {
                    x[i] += alpha * d[i];
                    r[i] -= alpha * q[i];
                }
                rnorm = sqrtf(dot(&r[..n], &r[..n]));
                pre(&r[..n], &mut q[..n]);
                let rz_new = dot(&r[..n], &q[..n]);
                let beta = rz_new / rz;
                rz = rz_new;
                for i in 0..n {
                    d[i] = q[i] + beta * d[i];
                }
                *it += 1;
            }
        },
    )
}

/// Runs the solver chosen by `kind`.
pub fn solve<const N: usize, A: Operator>(
    kind: LinearSolverKind,
    a: &A,
    b: &[f32],
    x: &mut [f32],
    w: &mut Work<N>,
    tolerance: f32,
    max_iterations: u32,
) -> SolveReport {
    match kind {
        LinearSolverKind::Jacobi => Jacobi::solve(a, b, x, w, tolerance, max_iterations),
        LinearSolverKind::Pcg => Pcg::solve(a, b, x, w, tolerance, max_iterations),
        LinearSolverKind::PcgSgs => PcgSgs::solve(a, b, x, w, tolerance, max_iterations),
        // The coarse level needs the particles and storage: the solver
        // builds it (`Solver::solve_pressure`); here, the diagonal alone.
        LinearSolverKind::PcgCoarse => Pcg::solve(a, b, x, w, tolerance, max_iterations),
    }
}
