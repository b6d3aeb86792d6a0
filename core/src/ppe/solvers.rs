//! The f32 solvers of the PPE behind one interface ([`LinearSolver`]).

use super::*;

/// `S` sums of `term(k)` over `k = 0 .. n` in the fixed order of every
/// dot product of the solvers: entry `k` of each full group of four into
/// partial sum `k mod 4`, the last `n mod 4` entries into the first, then
/// `(s0 + s1) + (s2 + s3)`. `term` is called once for each `k`, in
/// increasing order, so a pass that computes a vector can take its dot
/// products on the way with the bits of [`dot`] after it.
#[inline(always)]
pub fn ordered_sums<const S: usize>(n: usize, mut term: impl FnMut(usize) -> [f32; S]) -> [f32; S] {
    let mut acc = [[0.0f32; S]; 4];
    let full = n - n % 4;
    let mut k = 0;
    while k < full {
        for (l, a) in acc.iter_mut().enumerate() {
            let t = term(k + l);
            for s in 0..S {
                a[s] += t[s];
            }
        }
        k += 4;
    }
    while k < n {
        let t = term(k);
        for s in 0..S {
            acc[0][s] += t[s];
        }
        k += 1;
    }
    core::array::from_fn(|s| (acc[0][s] + acc[1][s]) + (acc[2][s] + acc[3][s]))
}

/// Dot product in a fixed order ([`ordered_sums`]): four interleaved
/// partial sums, combined as `(s0 + s1) + (s2 + s3)`. Deterministic, and
/// more accurate in f32 than one running sum.
#[inline]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    ordered_sums(n, |k| [a[k] * b[k]])[0]
}

/// `(sum r_i^2 / d_i, sum r_i^2)` in the fixed order of [`dot`]: the
/// preconditioned and the plain residual norms of PCG in one pass.
#[inline]
pub fn dot_precond(r: &[f32], d: &[f32]) -> (f32, f32) {
    let n = r.len().min(d.len());
    let [s, t] = ordered_sums(n, |k| {
        let a = r[k] * r[k];
        [a / d[k], a]
    });
    (s, t)
}

/// `x += alpha d`, `r -= alpha q`, and `r . r` in one pass (the bits of
/// the two updates followed by [`dot`]).
#[inline]
fn update_and_norm(x: &mut [f32], r: &mut [f32], d: &[f32], q: &[f32], alpha: f32) -> f32 {
    let n = x.len().min(r.len()).min(d.len()).min(q.len());
    ordered_sums(n, |k| {
        x[k] += alpha * d[k];
        r[k] -= alpha * q[k];
        [r[k] * r[k]]
    })[0]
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

/// A system `A x = b` with `b != 0` and its stopping rule: what the
/// iterations of every solver read besides `x` and the work vectors.
pub struct System<'a, A> {
    a: &'a A,
    b: &'a [f32],
    /// `|b|`, not zero: the residuals are relative to it.
    bnorm: f32,
    tolerance: f32,
    max_iterations: u32,
}

impl<'a, A: Operator> System<'a, A> {
    /// The system of rows `0..a.rows()`; for `b = 0`, the exact solution
    /// `x = 0` instead, as a finished report.
    pub fn new(
        a: &'a A,
        b: &'a [f32],
        x: &mut [f32],
        tolerance: f32,
        max_iterations: u32,
    ) -> Result<Self, SolveReport> {
        let n = a.rows();
        let bnorm = sqrtf(dot(&b[..n], &b[..n]));
        if bnorm == 0.0 {
            x[..n].iter_mut().for_each(|v| *v = 0.0);
            return Err(SolveReport {
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
        Ok(System {
            a,
            b,
            bnorm,
            tolerance,
            max_iterations,
        })
    }

    fn rows(&self) -> usize {
        self.a.rows()
    }

    /// The true residual `r = b - A x`, and its norm relative to `|b|`.
    fn residual(&self, x: &[f32], r: &mut [f32]) -> f32 {
        let n = self.rows();
        self.a.apply(x, r);
        for i in 0..n {
            r[i] = self.b[i] - r[i];
        }
        sqrtf(dot(&r[..n], &r[..n])) / self.bnorm
    }

    /// Whether to iterate on at relative residual `res` after `it`
    /// iterations.
    fn goes_on(&self, res: f32, it: u32) -> bool {
        res > self.tolerance && it < self.max_iterations
    }

    /// The report of a solve that ends at relative residual `residual`.
    fn report(&self, iterations: u32, residual: f32) -> SolveReport {
        SolveReport {
            iterations,
            residual,
            converged: residual <= self.tolerance,
        }
    }
}

/// A solver of `A x = b` for the PPE matrix. `x` holds the initial guess
/// (warm start) on entry and the solution on exit.
pub trait LinearSolver {
    /// Solves rows `0..a.rows()` (the step builds its [`System`] itself,
    /// after its coarse level: [`System::new`], then [`iterate`] or
    /// [`pcg_with`]).
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    fn solve<const N: usize, A: Operator>(
        a: &A,
        b: &[f32],
        x: &mut [f32],
        w: &mut Work<N>,
        tolerance: f32,
        max_iterations: u32,
    ) -> SolveReport {
        match System::new(a, b, x, tolerance, max_iterations) {
            Ok(s) => Self::iterate(&s, x, w),
            Err(zero) => zero,
        }
    }

    /// Iterates on `s` from the guess `x`.
    fn iterate<const N: usize, A: Operator>(
        s: &System<'_, A>,
        x: &mut [f32],
        w: &mut Work<N>,
    ) -> SolveReport;
}

/// The restart loop of both CG variants. In f32 the recurrence's residual
/// drifts from the true one; when the recurrence claims convergence but the
/// true residual does not, CG is restarted from the true residual (at most
/// `RESTARTS` times, and only while that still halves it). `cycle(x, r,
/// res, it)` runs one CG cycle from the true residual `r` (relative norm
/// `res`), counting its iterations in `it`. The report carries the true
/// residual, not the recurrence's.
fn restarted<A: Operator>(
    s: &System<'_, A>,
    x: &mut [f32],
    r: &mut [f32],
    mut cycle: impl FnMut(&mut [f32], &mut [f32], f32, &mut u32),
) -> SolveReport {
    const RESTARTS: u32 = 4;
    let mut it = 0;
    let mut res = s.residual(x, r);
    let mut restarts = 0;
    while s.goes_on(res, it) {
        cycle(x, r, res, &mut it);
        let new_res = s.residual(x, r);
        let gained = new_res < 0.5 * res;
        res = new_res;
        restarts += 1;
        if restarts > RESTARTS || !gained {
            break;
        }
    }
    s.report(it, res)
}

/// One CG step's product `q = A d` and length `alpha = rz / (d . q)`;
/// `None` at a breakdown (`d . q <= 0`: the exact solution or a loss of
/// precision).
fn step_length<A: Operator>(a: &A, d: &[f32], q: &mut [f32], rz: f32) -> Option<f32> {
    let n = a.rows();
    a.apply(d, q);
    let dq = dot(&d[..n], &q[..n]);
    if !(dq > 0.0) {
        return None;
    }
    Some(rz / dq)
}

/// Jacobi iteration: `x_i <- (b_i - sum_j A_ij x_j) / A_ii`.
pub struct Jacobi;

impl LinearSolver for Jacobi {
    fn iterate<const N: usize, A: Operator>(
        s: &System<'_, A>,
        x: &mut [f32],
        Work { r, q, .. }: &mut Work<N>,
    ) -> SolveReport {
        let n = s.rows();
        let mut it = 0;
        // Check the residual every few sweeps only: it costs a sweep itself.
        const CHECK: u32 = 8;
        let mut res = s.residual(x, r);
        while s.goes_on(res, it) {
            s.a.jacobi_sweep(s.b, x, q);
            x[..n].copy_from_slice(&q[..n]);
            it += 1;
            if it % CHECK == 0 || it == s.max_iterations {
                let new_res = s.residual(x, r);
                // Stagnation at the f32 limit: further sweeps gain nothing.
                let stalled = !(new_res < res);
                res = new_res;
                if stalled {
                    break;
                }
            }
        }
        s.report(it, res)
    }
}

/// Conjugate gradients with the Jacobi (diagonal) preconditioner. Passes
/// over the unknowns per iteration besides the product: `d . q`; `x` and
/// `r` updated with both norms of [`dot_precond`] on the way; `d = r / diag
/// + beta d`: three (four before the norms were taken on the way).
pub struct Pcg;

impl LinearSolver for Pcg {
    fn iterate<const N: usize, A: Operator>(
        s: &System<'_, A>,
        x: &mut [f32],
        Work { r, d, q }: &mut Work<N>,
    ) -> SolveReport {
        let n = s.rows();
        let diag = s.a.diag();
        // The preconditioned residual `z = r / diag` is never stored: it is
        // formed where it is used.
        restarted(s, x, r, |x, r, _, it| {
            let (mut rz, rr) = dot_precond(&r[..n], diag);
            let mut rnorm = sqrtf(rr);
            for i in 0..n {
                d[i] = r[i] / diag[i];
            }
            while s.goes_on(rnorm / s.bnorm, *it) {
                let Some(alpha) = step_length(s.a, d, q, rz) else {
                    break;
                };
                // The updates with `dot_precond` on the way (its bits).
                let [rz_new, rr] = ordered_sums(n, |i| {
                    x[i] += alpha * d[i];
                    r[i] -= alpha * q[i];
                    let a = r[i] * r[i];
                    [a / diag[i], a]
                });
                let beta = rz_new / rz;
                rz = rz_new;
                for i in 0..n {
                    d[i] = r[i] / diag[i] + beta * d[i];
                }
                rnorm = sqrtf(rr);
                *it += 1;
            }
        })
    }
}

/// Conjugate gradients with the symmetric Gauss-Seidel preconditioner
/// `M = (D - L) D^-1 (D - U)` (`A = D - L - U`): a forward and a backward
/// sweep over `A` per iteration, no storage beyond [`Work`].
pub struct PcgSgs;

impl LinearSolver for PcgSgs {
    fn iterate<const N: usize, A: Operator>(
        s: &System<'_, A>,
        x: &mut [f32],
        w: &mut Work<N>,
    ) -> SolveReport {
        pcg_with(s, x, w, |r, z| {
            s.a.sgs(r, z);
            dot(r, z)
        })
    }
}

/// Conjugate gradients with the preconditioner `pre(r, z)` (`z = M^-1 r`,
/// `M` symmetric positive definite, e.g. [`crate::coarse::Coarse`]), which
/// returns `r . z` in the order of [`dot`] (taken in its own last pass).
///
/// Passes over the unknowns per iteration besides the product: `d . q`; `x`
/// and `r` updated with `r . r` on the way; the preconditioner's (two for
/// the coarse level, `r . z` in the second); `d = z + beta d`: five (seven
/// before `r . r` and `r . z` were taken on the way, the same bits).
pub fn pcg_with<const N: usize, A: Operator>(
    s: &System<'_, A>,
    x: &mut [f32],
    Work { r, d, q }: &mut Work<N>,
    mut pre: impl FnMut(&[f32], &mut [f32]) -> f32,
) -> SolveReport {
    let n = s.rows();
    restarted(s, x, r, |x, r, res, it| {
        // z lives in q between the preconditioner and the next product.
        let mut rz = pre(&r[..n], &mut q[..n]);
        d[..n].copy_from_slice(&q[..n]);
        let mut rnorm = res * s.bnorm;
        while s.goes_on(rnorm / s.bnorm, *it) {
            let Some(alpha) = step_length(s.a, d, q, rz) else {
                break;
            };
            rnorm = sqrtf(update_and_norm(
                &mut x[..n],
                &mut r[..n],
                &d[..n],
                &q[..n],
                alpha,
            ));
            let rz_new = pre(&r[..n], &mut q[..n]);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                d[i] = q[i] + beta * d[i];
            }
            *it += 1;
        }
    })
}

/// Iterates on `s` with the solver chosen by `kind`.
pub fn iterate<const N: usize, A: Operator>(
    kind: LinearSolverKind,
    s: &System<'_, A>,
    x: &mut [f32],
    w: &mut Work<N>,
) -> SolveReport {
    match kind {
        LinearSolverKind::Jacobi => Jacobi::iterate(s, x, w),
        LinearSolverKind::Pcg => Pcg::iterate(s, x, w),
        LinearSolverKind::PcgSgs => PcgSgs::iterate(s, x, w),
        // The coarse level needs the particles and storage: the solver
        // builds it (`Solver::solve_pressure`) and calls [`pcg_with`];
        // here, the diagonal alone.
        LinearSolverKind::PcgCoarse => Pcg::iterate(s, x, w),
    }
}
