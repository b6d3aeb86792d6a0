//! The MPS particle-interaction models: number density (5), gradient (4) and
//! Laplacian (6), over the neighbours the [`Grid`] yields.
//!
//! `include(j)` selects which neighbours take part (for example, dummy wall
//! particles count in the number density but not in the gradient).

use crate::config::GradientForm;
use crate::grid::Grid;
use crate::kernel::{weight, R_MIN_FRACTION};
use crate::math::{minf, sqrtf};
use crate::scalar::Scalar;

/// Dimension of space, `d` in (4) and (6).
pub const DIM: f32 = 2.0;

/// Number density of particle `i`, eq. (5), in f32 (lengths in metres).
#[inline]
pub fn number_density<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    re: f32,
    include: impl Fn(usize) -> bool,
) -> f32 {
    let mut n = 0.0f32;
    grid.for_each_neighbour(x, y, i, re, |j, _, _, r2| {
        if include(j) {
            n += weight(sqrtf(r2), re);
        }
    });
    n
}

/// The directions around particle `i` that hold a neighbour within `re`
/// for which `include(j, r^2)` holds: bit `s` for the sector of 45 deg centred on direction
/// `s x 45 deg` (counter-clockwise from +x), centred on the axes and the
/// diagonals so that a square or triangular lattice's neighbours sit inside
/// them, not on their edges. No transcendental function: a sector follows
/// from the signs of the offset and the ratio of its components against
/// `tan 22.5 deg`.
#[inline]
pub fn sectors<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    re: f32,
    include: impl Fn(usize, f32) -> bool,
) -> u8 {
    const TAN_22_5: f32 = 0.414_213_57;
    let mut mask = 0u8;
    grid.for_each_neighbour(x, y, i, re, |j, dx, dy, r2| {
        if !include(j, r2) {
            return;
        }
        let (ax, ay) = (dx.abs(), dy.abs());
        let s = if ay < TAN_22_5 * ax {
            if dx > 0.0 {
                0
            } else {
                4
            }
        } else if ax < TAN_22_5 * ay {
            if dy > 0.0 {
                2
            } else {
                6
            }
        } else {
            match (dx > 0.0, dy > 0.0) {
                (true, true) => 1,
                (false, true) => 3,
                (false, false) => 5,
                (true, false) => 7,
            }
        };
        mask |= 1 << s;
    });
    mask
}

/// Whether [`sectors`] are all filled: the particle's neighbours surround
/// it (a full neighbourhood; a particle at a free surface has an empty
/// half-plane, three sectors or more).
#[inline]
pub fn surrounded<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    re: f32,
    include: impl Fn(usize) -> bool,
) -> bool {
    sectors(grid, x, y, i, re, |j, _| include(j)) == u8::MAX
}

/// The longest run of consecutive empty sectors of a [`sectors`] mask,
/// around the circle (0 to 8): the widest free direction, in 45 deg.
#[inline]
pub fn widest_gap(mask: u8) -> u32 {
    if mask == 0 {
        return 8;
    }
    // Rotate so that a filled sector comes last; then the runs of zeros do
    // not wrap.
    let r = mask.rotate_right(mask.trailing_zeros() + 1);
    let (mut best, mut run) = (0u32, 0u32);
    for s in 0..8 {
        if r & (1 << s) == 0 {
            run += 1;
            best = best.max(run);
        } else {
            run = 0;
        }
    }
    best
}

/// [`number_density`] (5) over the neighbours of `include_n`, and the
/// velocity divergence with the gradient model (4), `d/n0 sum (u_j - u_i).
/// (r_j - r_i) w / r^2`, over those of `include_d` (the divergence and
/// mixed PPE sources, after Tanaka & Masunaga 2010), in one pass over the
/// grid: one kernel evaluation per pair serves both sums, each summed in
/// the grid's order.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn density_and_divergence<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    u: &[f32],
    v: &[f32],
    i: usize,
    re: f32,
    n0: f32,
    include_n: impl Fn(usize) -> bool,
    include_d: impl Fn(usize) -> bool,
) -> (f32, f32) {
    let r2min = (re * R_MIN_FRACTION) * (re * R_MIN_FRACTION);
    let (ui, vi) = (u[i], v[i]);
    let (mut n, mut s) = (0.0f32, 0.0f32);
    grid.for_each_neighbour(x, y, i, re, |j, dx, dy, r2| {
        let (in_n, in_d) = (include_n(j), include_d(j));
        if !(in_n || in_d) {
            return;
        }
        let w = weight(sqrtf(r2), re);
        if in_n {
            n += w;
        }
        if in_d {
            let r2c = if r2 < r2min { r2min } else { r2 };
            s += ((u[j] - ui) * dx + (v[j] - vi) * dy) * w / r2c;
        }
    });
    (n, DIM / n0 * s)
}

/// Number density of particle `i`, eq. (5), evaluated in any [`Scalar`]
/// (e.g. fixed point): offsets are converted to units of `l0` first, so the
/// kernel sees values of order 1. Same neighbours, same order as
/// [`number_density`].
pub fn number_density_in<S: Scalar, const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    i: usize,
    l0: f32,
    re_l0: f32,
    include: impl Fn(usize) -> bool,
) -> S {
    let inv = 1.0 / l0;
    let re = S::from_f32(re_l0);
    let mut n = S::ZERO;
    grid.for_each_neighbour(x, y, i, re_l0 * l0, |j, dx, dy, _| {
        if include(j) {
            let sx = S::from_f32(dx * inv);
            let sy = S::from_f32(dy * inv);
            let r = sx.mul(sx).add(sy.mul(sy)).sqrt();
            n = n.add(weight(r, re));
        }
    });
    n
}

/// `min(P_i, min_j P_j)` over the included neighbours of `i` within `re`:
/// the `P^_i` of the stabilised gradient.
#[inline]
pub fn neighbour_min<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    p: &[f32],
    i: usize,
    re: f32,
    include: impl Fn(usize) -> bool,
) -> f32 {
    let mut m = p[i];
    grid.for_each_neighbour(x, y, i, re, |j, _, _, _| {
        if include(j) {
            m = minf(m, p[j]);
        }
    });
    m
}

/// Pressure gradient of particle `i`, eq. (4), in the given `form`.
///
/// One pass gathers `A = sum P_j e_ij f` and `B = sum e_ij f`, with
/// `e_ij = r_j - r_i` and `f = w / r^2`; then, times `d/n0`:
/// - printed (4): `A - P_i B`;
/// - stabilised (Koshizuka & Oka 1996): `A - P^_i B`;
/// - pairwise: `A + P_i B`, i.e. `sum (P_i + P_j) e_ij f`.
///
/// `pmin` holds `P^` ([`neighbour_min`]) for the stabilised form and is not
/// read by the others.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn gradient<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    p: &[f32],
    pmin: &[f32],
    i: usize,
    re: f32,
    n0: f32,
    form: GradientForm,
    include: impl Fn(usize) -> bool,
) -> (f32, f32) {
    let r2min = (re * R_MIN_FRACTION) * (re * R_MIN_FRACTION);
    let (mut ax, mut ay, mut bx, mut by) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    grid.for_each_neighbour(x, y, i, re, |j, dx, dy, r2| {
        if include(j) {
            let r2c = if r2 < r2min { r2min } else { r2 };
            let f = weight(sqrtf(r2), re) / r2c;
            ax += p[j] * dx * f;
            ay += p[j] * dy * f;
            bx += dx * f;
            by += dy * f;
        }
    });
    let c = DIM / n0;
    match form {
        GradientForm::Printed => (c * (ax - p[i] * bx), c * (ay - p[i] * by)),
        GradientForm::Stabilised => (c * (ax - pmin[i] * bx), c * (ay - pmin[i] * by)),
        GradientForm::Pairwise => (c * (ax + p[i] * bx), c * (ay + p[i] * by)),
    }
}

/// Laplacian of the field `phi` at particle `i`, eq. (6), with the initial
/// density `n0` and `lambda` (m^2) of eq. (7) for radius `re`. (The paper
/// prints `n_i` in the denominator; Koshizuka & Oka use `n0`, which keeps the
/// PPE matrix symmetric. On the initial lattice the two coincide.)
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn laplacian<const N: usize>(
    grid: &Grid<N>,
    x: &[f32],
    y: &[f32],
    phi: &[f32],
    i: usize,
    re: f32,
    n0: f32,
    lambda: f32,
    include: impl Fn(usize) -> bool,
) -> f32 {
    let mut s = 0.0f32;
    let pi = phi[i];
    grid.for_each_neighbour(x, y, i, re, |j, _, _, r2| {
        if include(j) {
            s += (phi[j] - pi) * weight(sqrtf(r2), re);
        }
    });
    2.0 * DIM / (lambda * n0) * s
}
