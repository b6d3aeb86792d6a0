//! The matrix-free PPE operator: the pair stencil recomputed at every product.

use super::*;

/// The PPE operator recomputed from the particle positions at every product
/// (the matrix-free mode, chosen by a matrix capacity `M = 0`): no matrix
/// storage, at the price of a neighbour search and a kernel evaluation per
/// pair and product. Same pair weights as the assembled matrix.
pub struct MatrixFree<'a, const N: usize> {
    /// The particles, their grid and densities.
    pub particles: ParticleView<'a, N>,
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
    /// Calls `f(j, a_ij)` for every PPE neighbour `j` of row `i`.
    #[inline(always)]
    fn pairs(&self, i: usize, mut f: impl FnMut(usize, f32)) {
        let p = &self.particles;
        let rho_i = p.rho_of(i);
        p.pressure_neighbours(i, self.re, |j, r2| {
            f(
                j,
                pair_coefficient(self.coef, r2, self.re, rho_i, p.rho_of(j)),
            );
        });
    }
}

impl<const N: usize> MatrixFree<'_, N> {
    /// `sum_j a_ij x_j` over row `i`'s unknown neighbours.
    fn off_row(&self, i: usize, x: &[f32]) -> f32 {
        if self.particles.flags[i] & UNKNOWN == 0 {
            return 0.0;
        }
        let mut acc = 0.0f32;
        self.pairs(i, |j, a| {
            if self.particles.flags[j] & UNKNOWN != 0 {
                acc += a * x[j];
            }
        });
        acc
    }
    /// The same sum restricted to `j < i` (`lower`) or `j > i`.
    fn off_row_part(&self, i: usize, x: &[f32], lower: bool) -> f32 {
        if self.particles.flags[i] & UNKNOWN == 0 {
            return 0.0;
        }
        let mut acc = 0.0f32;
        self.pairs(i, |j, a| {
            if self.particles.flags[j] & UNKNOWN != 0 && (j < i) == lower {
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
            if self.particles.flags[i] & UNKNOWN == 0 {
                y[i] = self.diag[i] * x[i];
                continue;
            }
            let xi = x[i];
            let mut acc = 0.0f32;
            self.pairs(i, |j, a| {
                let xj = if self.particles.flags[j] & UNKNOWN != 0 {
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
