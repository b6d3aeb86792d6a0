//! The blended discrete projection operator: the divergence of the
//! pressure gradient (4), built from the particle pairs.

use super::*;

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
