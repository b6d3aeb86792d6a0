//! The MPS weight function (3) and the constants of the initial arrangement:
//! the particle number density `n0` (5) and the Laplacian coefficient
//! `lambda` (7).

use crate::scalar::Scalar;

/// Smallest distance, as a fraction of `re`, at which the kernel is
/// evaluated. Eq. (3) is singular at `r = 0`; coincident particles (which the
/// collision model keeps apart) are treated as if `1e-4 re` apart so that
/// values stay finite in f32 and in I16F16.
pub const R_MIN_FRACTION: f32 = 1.0e-4;

/// Weight function, eq. (3): `w(r) = re/r - 1` for `0 <= r < re`, else 0.
///
/// ```
/// use mps_core::kernel::weight;
/// assert_eq!(weight(1.0f32, 2.0), 1.0);
/// assert_eq!(weight(2.0f32, 2.0), 0.0);
/// ```
#[inline(always)]
pub fn weight<S: Scalar>(r: S, re: S) -> S {
    if !(r < re) {
        return S::ZERO;
    }
    let rmin = re.mul(S::from_f32(R_MIN_FRACTION));
    let r = if r < rmin { rmin } else { r };
    re.div(r).sub(S::ONE)
}

/// Number density of one particle, eq. (5), from the squared distances of its
/// neighbours (any order; the caller fixes it).
pub fn number_density<S: Scalar, I: IntoIterator<Item = S>>(r2: I, re: S) -> S {
    let mut n = S::ZERO;
    for d2 in r2 {
        n = n.add(weight(d2.sqrt(), re));
    }
    n
}

/// Constants of the full regular square lattice for one kernel radius.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Lattice {
    /// Kernel radius in units of `l0`.
    pub re: f32,
    /// Initial particle number density `n0`, eq. (5) (dimensionless).
    pub n0: f32,
    /// `lambda` of eq. (7) in units of `l0^2`.
    pub lambda: f32,
    /// Response of the number density to a volumetric strain, relative to
    /// the true one: `(1/n0) dn/d(epsilon_v)` on the lattice, i.e.
    /// `sum (re/r) / (d n0) = (n0 + neighbours) / (d n0)` for the kernel (3).
    /// Scaling the lattice by `1 - e` raises `n` by `e sum re/r` while the
    /// area falls by `d e`; 1.417 at `re = 2.1`, 1.12 at `4.0`.
    pub strain: f32,
}

impl Lattice {
    /// `n0` and `lambda` for radius `re` (in `l0`), from the integer offsets
    /// `(i, j) != (0, 0)` of the square lattice: `r = sqrt(i^2 + j^2)`.
    /// Summed in f64 in a fixed order, then rounded to f32. Returns `None`
    /// when `re` is not finite or not in `(1, 64]` (a radius below one
    /// spacing has no neighbours).
    pub fn new(re: f32) -> Option<Lattice> {
        if !(re > 1.0 && re <= 64.0) {
            return None;
        }
        let re64 = re as f64;
        let k = re as i32 + 1;
        let mut sw = 0.0f64;
        let mut swr2 = 0.0f64;
        let mut count = 0u32;
        let mut i = -k;
        while i <= k {
            let mut j = -k;
            while j <= k {
                if i != 0 || j != 0 {
                    let r2 = (i * i + j * j) as f64;
                    let r = crate::math::sqrt(r2);
                    if r < re64 {
                        let w = re64 / r - 1.0;
                        sw += w;
                        swr2 += w * r2;
                        count += 1;
                    }
                }
                j += 1;
            }
            i += 1;
        }
        Some(Lattice {
            re,
            n0: sw as f32,
            lambda: (swr2 / sw) as f32,
            strain: ((sw + count as f64) / (2.0 * sw)) as f32,
        })
    }
}
