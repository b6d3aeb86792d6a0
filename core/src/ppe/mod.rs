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
//!
//! Here: the pair stencil ([`pair_coefficient`]) and the densities
//! ([`Densities`]) of eq. (9), the [`Operator`] interface and the solvers'
//! scratch ([`Work`]). The operators are in `csr` (assembled matrix),
//! `matrix_free` and `projection`; the solvers in `solvers`.

use crate::capacity::MAX_BODIES;
use crate::config::LinearSolverKind;
use crate::error::{fits, require, Error, Param};
use crate::grid::Grid;
use crate::kernel::{weight, R_MIN_FRACTION};
use crate::math::sqrtf;
use crate::particles::{Kind, Particles, ACTIVE, UNKNOWN};
use core::ops::Range;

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

/// The particles as the PPE operators read them: this step's neighbour
/// grid, the positions, flags, kinds and bodies, and the densities of
/// eq. (9). The one home of the operators' neighbour rule
/// ([`ParticleView::pressure_neighbours`]).
#[derive(Clone, Copy)]
pub struct ParticleView<'a, const N: usize> {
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
}

impl<'a, const N: usize> ParticleView<'a, N> {
    /// The view of the particles `p` binned in `grid`, and beside it their
    /// pressure, which the solve writes while the operators read the view.
    pub fn split_pressure(
        grid: &'a Grid<N>,
        p: &'a mut Particles<N>,
        densities: Densities,
    ) -> (Self, &'a mut [f32; N]) {
        let view = ParticleView {
            grid,
            x: &p.x,
            y: &p.y,
            flags: &p.flags,
            kind: &p.kind,
            body: &p.body,
            densities,
        };
        (view, &mut p.p)
    }

    /// The density of particle `j` in the PPE.
    #[inline(always)]
    pub fn rho_of(&self, j: usize) -> f32 {
        self.densities.of(self.kind[j], self.body[j])
    }

    /// Calls `f(j, r2)` for every neighbour `j` of `i` within `re` that
    /// enters the pressure terms (active, not a dummy), `r2` its squared
    /// distance, in the grid's order.
    #[inline(always)]
    pub fn pressure_neighbours(&self, i: usize, re: f32, mut f: impl FnMut(usize, f32)) {
        let (flags, kind) = (self.flags, self.kind);
        self.grid
            .for_each_neighbour(self.x, self.y, i, re, |j, _, _, r2| {
                if flags[j] & ACTIVE == 0 || !kind[j].in_pressure_terms() {
                    return;
                }
                f(j, r2);
            });
    }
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
    /// What lists this operator's Galerkin coarse entries ([`CoarseEntries`]),
    /// or `None` when it cannot (then the coarse level probes it with
    /// products instead, [`crate::coarse`]).
    fn coarse_lister(&self) -> Option<&dyn CoarseEntries> {
        None
    }
}

/// What [`CoarseEntries::list`] calls for each term: `add(I, J, v)`.
pub type CoarseAdd<'a> = &'a mut dyn FnMut(usize, usize, f32);

/// The Galerkin coarse operator `P^T A P` of the piecewise-constant
/// prolongation from aggregates to rows, listed entry by entry. `Sync`, so
/// that two threads may list the two halves of the coarse rows (with the
/// `parallel` feature; see [`crate::coarse`]).
pub trait CoarseEntries: Sync {
    /// Calls `add(I, J, v)`, which adds `v` to `(P^T A P)_IJ` (both
    /// triangles), for the coarse rows `I` in `rows` (`agg[i]` the
    /// aggregate of row `i`, [`u16::MAX`] for a row outside the coarse
    /// level). Each entry receives its terms in the same order whatever
    /// `rows` is, so listing the rows in two parts gives the bits of one
    /// listing. Returns `false` when the entries cannot be listed.
    fn list(&self, agg: &[u16], rows: Range<usize>, add: CoarseAdd<'_>) -> bool;
}

/// An operator that counts its products ([`Operator::apply`] and
/// [`Operator::jacobi_sweep`]), for the step's report.
pub struct Counted<'a, A: Operator> {
    op: &'a A,
    count: core::cell::Cell<u32>,
}

impl<'a, A: Operator> Counted<'a, A> {
    /// `op`, counting from zero.
    pub fn new(op: &'a A) -> Self {
        Counted {
            op,
            count: core::cell::Cell::new(0),
        }
    }

    /// Products so far.
    pub fn count(&self) -> u32 {
        self.count.get()
    }

    fn tick(&self) {
        self.count.set(self.count.get().saturating_add(1));
    }
}

impl<A: Operator> Operator for Counted<'_, A> {
    fn rows(&self) -> usize {
        self.op.rows()
    }
    fn diag(&self) -> &[f32] {
        self.op.diag()
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        self.tick();
        self.op.apply(x, y)
    }
    fn jacobi_sweep(&self, b: &[f32], x: &[f32], out: &mut [f32]) {
        self.tick();
        self.op.jacobi_sweep(b, x, out)
    }
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        self.op.sgs(r, z)
    }
    fn coarse_lister(&self) -> Option<&dyn CoarseEntries> {
        self.op.coarse_lister()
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

mod coefficient_cache;
mod csr;
mod matrix_free;
mod projection;
mod row_writer;
mod solvers;

pub use coefficient_cache::*;
pub use csr::*;
pub use matrix_free::*;
pub use projection::*;
use row_writer::RowState;
pub use row_writer::RowWriter;
pub use solvers::*;
