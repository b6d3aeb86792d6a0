//! The blended discrete projection operator: the divergence of the
//! pressure gradient (4), built from the particle pairs.

use super::*;
use core::cell::RefCell;
use core::ops::Range;

/// What the projection operator needs of the particles: the neighbour
/// rule, the kernel and the densities of the divergence `D` and the
/// pairwise gradient `G = -D^T` at the small radius.
pub struct ProjectionParts<'a, const N: usize> {
    /// The particles, their grid and densities.
    pub particles: ParticleView<'a, N>,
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

impl<const N: usize> ProjectionParts<'_, N> {
    /// Whether particle `j` is moved by the pressure (fluid, free bodies).
    #[inline(always)]
    fn moving(&self, j: usize) -> bool {
        let p = &self.particles;
        match p.kind[j] {
            Kind::Fluid => true,
            Kind::Rigid => self.free[p.body[j] as usize],
            _ => false,
        }
    }

    /// Calls `f(k, c)` with the scalar `c = (d/n0) w / r^2` of every
    /// neighbour `k` of `j` (active, not a dummy), in the grid's order.
    #[inline(always)]
    pub(super) fn scalars(&self, j: usize, mut f: impl FnMut(usize, f32)) {
        let re = self.re;
        let r2min = (re * R_MIN_FRACTION) * (re * R_MIN_FRACTION);
        self.particles.pressure_neighbours(j, re, |k, r2| {
            let r2c = if r2 < r2min { r2min } else { r2 };
            f(k, self.c0 * weight(sqrtf(r2), re) / r2c);
        });
    }

    /// Calls `f(k, cx, cy)` with `c_jk = (d/n0) w (r_k - r_j) / r^2` for
    /// every neighbour `k` of `j` (active, not a dummy), in the grid's order:
    /// the coefficients of the divergence and gradient models (4).
    #[inline(always)]
    fn coefficients(&self, j: usize, mut f: impl FnMut(usize, f32, f32)) {
        let (x, y) = (self.particles.x, self.particles.y);
        let (xj, yj) = (x[j], y[j]);
        // `r_k - r_j` as the grid computes it, so that the cached rows give
        // the same bits.
        self.scalars(j, |k, c| f(k, c * (x[k] - xj), c * (y[k] - yj)));
    }

    /// Whether row `j`'s coefficients are ever read: by the product (active
    /// particles that the pressure moves) or by the diagonal (unknowns).
    #[inline(always)]
    pub(super) fn needed(&self, j: usize) -> bool {
        let f = self.particles.flags[j];
        (f & ACTIVE != 0 && self.moving(j)) || f & UNKNOWN != 0
    }

    /// Row `j` of the coefficients, as [`Self::coefficients`], read from
    /// the cache at `*cursor` (and the cursor moved past it) when there is
    /// one. Rows must be walked in order, each once per walk.
    #[inline(always)]
    fn row(&self, j: usize, cursor: &mut usize, mut f: impl FnMut(usize, f32, f32)) {
        match self.cache {
            Some(cache) => {
                let Some((_, start, end)) = row_span(cache.col, *cursor) else {
                    return;
                };
                *cursor = end;
                let (col, c) = (&cache.col[start..end], &cache.c[start..end]);
                for (k, cc) in col.chunks_exact(2).zip(c.chunks_exact(2)) {
                    f(k[0] as usize, cc[0], cc[1]);
                }
            }
            None => self.coefficients(j, f),
        }
    }

    /// Moves `cursor` past row `j` without reading it.
    #[inline(always)]
    fn skip(&self, cursor: &mut usize) {
        if let Some(cache) = self.cache {
            if let Some((_, _, end)) = row_span(cache.col, *cursor) {
                *cursor = end;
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
            out[i] = if self.particles.flags[i] & UNKNOWN != 0 {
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
                s += (cx * cx + cy * cy) / self.particles.rho_of(j);
            }
        };
        if cached {
            self.row(i, cursor, &mut add);
        } else {
            self.coefficients(i, &mut add);
        }
        if self.moving(i) {
            s += (bx * bx + by * by) / self.particles.rho_of(i);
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
    terms: ProjectionTerms<'a, N, L>,
    /// The cached product's scratch ([`SCRATCH_PER_ROW`] per row): the
    /// unknowns' part of the argument and the two components of `g`.
    scratch: RefCell<&'a mut [f32]>,
}

/// The terms of a [`Projection`] without its product's scratch: shared
/// references only, so two threads may list its coarse entries at once.
struct ProjectionTerms<'a, const N: usize, L> {
    parts: ProjectionParts<'a, N>,
    lap: &'a L,
    blend: f32,
    comp: f32,
}

impl<'a, const N: usize, L: Operator> Projection<'a, N, L> {
    /// The operator around the Laplacian `lap` (whose diagonal must hold
    /// the blended diagonal, see [`Csr::set_diag`]); `comp = alpha/dt^2`;
    /// `scratch` the slots after the cached rows (see [`CacheFill`]; a
    /// cached product needs [`SCRATCH_PER_ROW`] per row).
    pub fn new(
        parts: ProjectionParts<'a, N>,
        lap: &'a L,
        blend: f32,
        comp: f32,
        scratch: &'a mut [f32],
    ) -> Self {
        Projection {
            terms: ProjectionTerms {
                parts,
                lap,
                blend,
                comp,
            },
            scratch: RefCell::new(scratch),
        }
    }
}

impl<const N: usize, L: Operator> Projection<'_, N, L> {
    /// The `K` part of the product from the cached rows, as two gathers
    /// with the same bits as the grid-evaluated gather and scatter below:
    /// first `g_j = (1 - e) G_j x / rho_j` of every moving `j` into the
    /// scratch, then each unknown row `i` adds `B_i . g_i` and
    /// `c_ji . g_j = -c_ij . g_j` of its neighbours in ascending `j`, which
    /// is the order in which the scatter reaches it (the pair scalars are
    /// symmetric and `r_i - r_j = -(r_j - r_i)` exactly, so `c_ji = -c_ij`
    /// bit for bit). A `g_j` of zero adds nothing, as in the scatter.
    fn apply_cached(&self, cache: CoefficientCache<'_>, x: &[f32], y: &mut [f32]) -> bool {
        let pp = &self.terms.parts;
        let (e, comp) = (self.terms.blend, self.terms.comp);
        let k = 1.0 - e;
        let flags = pp.particles.flags;
        let n = pp.rows;
        let Ok(mut scratch) = self.scratch.try_borrow_mut() else {
            return false;
        };
        if scratch.len() < SCRATCH_PER_ROW * n || x.len() < n || y.len() < n {
            return false;
        }
        let (xm, g) = scratch.split_at_mut(n);
        let (gxs, gys) = g.split_at_mut(n);
        for i in 0..n {
            xm[i] = if flags[i] & UNKNOWN != 0 { x[i] } else { 0.0 };
        }
        let xm = &*xm;
        let (col, c) = (cache.col, cache.c);
        // Each piece of rows from its first row's slot.
        let cuts = &cache.cuts;
        let grads = (&mut gxs[..n], &mut gys[..n]);
        crate::par::chunked(grads, cuts, |rows, slot, (gx_out, gy_out)| {
            let mut s = slot;
            for (o, j) in rows.enumerate() {
                let Some((_, start, end)) = row_span(col, s) else {
                    return;
                };
                s = end;
                let (mut gx, mut gy) = (0.0f32, 0.0f32);
                if flags[j] & ACTIVE != 0 && pp.moving(j) {
                    let xj = xm[j];
                    for (kk, cc) in col[start..end]
                        .chunks_exact(2)
                        .zip(c[start..end].chunks_exact(2))
                    {
                        let xs = xj + xm[kk[0] as usize];
                        gx += cc[0] * xs;
                        gy += cc[1] * xs;
                    }
                    let sc = k / pp.particles.rho_of(j);
                    gx *= sc;
                    gy *= sc;
                }
                gx_out[o] = gx;
                gy_out[o] = gy;
            }
        });
        let (gxs, gys) = (&*gxs, &*gys);
        crate::par::chunked(&mut y[..n], cuts, |rows, slot, out| {
            let mut s = slot;
            for (o, i) in rows.clone().enumerate() {
                let Some((head, start, end)) = row_span(col, s) else {
                    // Past the cache (not filled for these rows): the
                    // blend alone, as the uncached path starts.
                    for (o, i) in (o..).zip(i..rows.end) {
                        out[o] = blended(flags[i], e, k, comp, out[o], x[i]);
                    }
                    return;
                };
                s = end;
                // The row's blend `e A_L x + (1 - e) alpha/dt^2 x` first,
                // then its `K` terms, as in the uncached path.
                let mixed = blended(flags[i], e, k, comp, out[o], x[i]);
                if flags[i] & UNKNOWN == 0 {
                    out[o] = mixed;
                    continue;
                }
                let (gxi, gyi) = (gxs[i], gys[i]);
                let mut acc = mixed;
                let pairs = (&col[start..end], &c[start..end]);
                let m = (end - start) / 2;
                // The pairs below i (by index), i's own term, the pairs above.
                let below = (col[head + 1] as usize).min(m);
                let gather = |acc: &mut f32, r: usize| {
                    let q = pairs.0[2 * r + 1] as usize;
                    let j = pairs.0[2 * q] as usize;
                    let (gx, gy) = (gxs[j], gys[j]);
                    if gx != 0.0 || gy != 0.0 {
                        *acc -= pairs.1[2 * q] * gx + pairs.1[2 * q + 1] * gy;
                    }
                };
                for r in 0..below {
                    gather(&mut acc, r);
                }
                if gxi != 0.0 || gyi != 0.0 {
                    acc += c[head] * gxi + c[head + 1] * gyi;
                }
                for r in below..m {
                    gather(&mut acc, r);
                }
                out[o] = acc;
            }
        });
        true
    }
}

/// Row `i`'s value of `e A_L x + (1 - e) (alpha/dt^2) x` from `lap = (A_L
/// x)_i` on an unknown (`k = 1 - e`, `comp = alpha/dt^2`), `x_i` on the
/// others: one expression for both paths of [`Projection`]'s product, so
/// that they round alike.
#[inline(always)]
fn blended(flags: u8, e: f32, k: f32, comp: f32, lap: f32, x: f32) -> f32 {
    if flags & UNKNOWN != 0 {
        e * lap + k * comp * x
    } else {
        x
    }
}

impl<const N: usize, L: Operator + Sync> Operator for Projection<'_, N, L> {
    fn rows(&self) -> usize {
        self.terms.parts.rows
    }
    fn diag(&self) -> &[f32] {
        self.terms.lap.diag()
    }
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        let pp = &self.terms.parts;
        let n = pp.rows;
        let e = self.terms.blend;
        let k = 1.0 - e;
        let flags = pp.particles.flags;
        let unknown = |i: usize| flags[i] & UNKNOWN != 0;
        let comp = self.terms.comp;
        self.terms.lap.apply(x, y);
        // The cached product takes each row's blend in its second gather
        // (one pass less over `y`); it touches nothing when it cannot run.
        if k != 0.0 && pp.cache.is_some_and(|c| self.apply_cached(c, x, y)) {
            return;
        }
        for i in 0..n {
            y[i] = blended(flags[i], e, k, comp, y[i], x[i]);
        }
        if k == 0.0 || pp.cache.is_some() {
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
            let s = k / pp.particles.rho_of(j);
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
        for i in 0..self.terms.parts.rows {
            out[i] = x[i] + (b[i] - out[i]) / d[i];
        }
    }
    fn coarse_lister(&self) -> Option<&dyn CoarseEntries> {
        Some(&self.terms)
    }
    /// No sweep of this operator is available: the diagonal instead (the
    /// configuration rejects the SGS-preconditioned CG with it).
    fn sgs(&self, r: &[f32], z: &mut [f32]) {
        let d = self.diag();
        for i in 0..self.terms.parts.rows {
            z[i] = r[i] / d[i];
        }
    }
}

impl<const N: usize, L: Operator + Sync> CoarseEntries for ProjectionTerms<'_, N, L> {
    /// `e P^T A_L P`, the compressibility `(1 - e) alpha/dt^2` of each
    /// unknown, and `P^T K P = sum_j s_j (P^T d_j)(P^T d_j)^T` over the
    /// moving `j`, `d_j` the column of `D` at `j` (`-B_j` at `j`, `c_kj =
    /// -c_jk` at its neighbours, both on the unknowns) and `s_j = (1 - e) /
    /// rho_j`; it needs the cached coefficients.
    fn list(&self, agg: &[u16], rows: Range<usize>, add: CoarseAdd<'_>) -> bool {
        let pp = &self.parts;
        let Some(cache) = pp.cache else {
            return false;
        };
        let (e, k) = (self.blend, 1.0 - self.blend);
        let n = pp.rows.min(agg.len());
        let Some(lap) = self.lap.coarse_lister() else {
            return false;
        };
        if !lap.list(agg, rows.clone(), &mut |i, j, v| add(i, j, e * v)) {
            return false;
        }
        let flags = pp.particles.flags;
        let coarse = |i: usize| flags[i] & UNKNOWN != 0 && agg[i] != u16::MAX;
        for i in 0..n {
            if coarse(i) && rows.contains(&(agg[i] as usize)) {
                let a = agg[i] as usize;
                add(a, a, k * self.comp);
            }
        }
        if k == 0.0 {
            return true;
        }
        // The aggregates that d_j touches, with its summed components.
        const MOST: usize = 16;
        let (col, c) = (cache.col, cache.c);
        let mut s = 0usize;
        for j in 0..n {
            let Some((head, start, end)) = row_span(col, s) else {
                return false;
            };
            s = end;
            if flags[j] & ACTIVE == 0 || !pp.moving(j) {
                continue;
            }
            let mut touched = [(0usize, 0.0f32, 0.0f32); MOST];
            let mut nt = 0usize;
            let mut put = |a: usize, dx: f32, dy: f32| -> bool {
                for t in touched[..nt].iter_mut() {
                    if t.0 == a {
                        t.1 += dx;
                        t.2 += dy;
                        return true;
                    }
                }
                if nt == MOST {
                    return false;
                }
                touched[nt] = (a, dx, dy);
                nt += 1;
                true
            };
            let mut fits = true;
            if coarse(j) {
                fits &= put(agg[j] as usize, -c[head], -c[head + 1]);
            }
            for (kk, cc) in col[start..end]
                .chunks_exact(2)
                .zip(c[start..end].chunks_exact(2))
            {
                let m = kk[0] as usize;
                if coarse(m) {
                    fits &= put(agg[m] as usize, -cc[0], -cc[1]);
                }
            }
            if !fits {
                return false;
            }
            let sj = k / pp.particles.rho_of(j);
            for &(a, ax, ay) in touched[..nt].iter().filter(|t| rows.contains(&t.0)) {
                for &(b, bx, by) in &touched[..nt] {
                    add(a, b, sj * (ax * bx + ay * by));
                }
            }
        }
        true
    }
}
