//! A small numeric trait so that the kernel (3) and the number density (5)
//! can be evaluated in `f32` or in fixed point on targets without an FPU.
//!
//! Fixed-point values are lengths in units of `l0` (the kernel only needs
//! `r / l0` and `re / l0`, all of order 1-10), stored as [`Fix`] = I16F16.
//!
//! ```
//! use mps_core::scalar::{Fix, Scalar};
//! use mps_core::kernel::weight;
//! let w32 = weight(1.0f32, 2.1f32);
//! let wfx = weight(Fix::from_f32(1.0), Fix::from_f32(2.1)).to_f32();
//! assert!((w32 - wfx).abs() < 1e-3);
//! ```

use fixed::types::I16F16;

/// The fixed-point type of the integer-friendly kernel: 16 integer bits,
/// 16 fraction bits (resolution 1.5e-5 l0, range +-32768 l0).
pub type Fix = I16F16;

/// Arithmetic the kernel and the number density need.
pub trait Scalar: Copy + PartialOrd {
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Conversion from f32 (rounds; saturates for fixed point, where NaN
    /// gives 0).
    fn from_f32(v: f32) -> Self;
    /// Conversion to f32.
    fn to_f32(self) -> f32;
    /// Sum.
    fn add(self, o: Self) -> Self;
    /// Difference.
    fn sub(self, o: Self) -> Self;
    /// Product (saturating for fixed point).
    fn mul(self, o: Self) -> Self;
    /// Quotient; the caller guarantees `o > 0` (saturating for fixed point).
    fn div(self, o: Self) -> Self;
    /// Square root of a non-negative value (negative gives 0).
    fn sqrt(self) -> Self;
}

impl Scalar for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn from_f32(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn to_f32(self) -> f32 {
        self
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        if self > 0.0 {
            crate::math::sqrtf(self)
        } else {
            0.0
        }
    }
}

impl Scalar for Fix {
    const ZERO: Self = Fix::ZERO;
    const ONE: Self = Fix::ONE;
    fn from_f32(v: f32) -> Self {
        // `saturating_from_num` panics on NaN; a fixed-point value has none.
        if v.is_nan() {
            Fix::ZERO
        } else {
            Fix::saturating_from_num(v)
        }
    }
    fn to_f32(self) -> f32 {
        self.to_num::<f32>()
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        self.saturating_add(o)
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        self.saturating_sub(o)
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        self.saturating_mul(o)
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        if o <= Fix::ZERO {
            return Fix::MAX;
        }
        self.saturating_div(o)
    }
    fn sqrt(self) -> Self {
        if self <= Fix::ZERO {
            return Fix::ZERO;
        }
        // sqrt(b / 2^16) = sqrt(b * 2^16) / 2^16: an integer square root of
        // the bits shifted by 16, exact (floor) and identical on every target.
        let b = (self.to_bits() as u64) << 16;
        Fix::from_bits(isqrt_u64(b) as i32)
    }
}

/// Floor of the square root of `v`, by the bitwise method (no floating point).
pub fn isqrt_u64(v: u64) -> u64 {
    let mut rem = v;
    let mut root = 0u64;
    let mut bit = 1u64 << 62;
    while bit > rem {
        bit >>= 2;
    }
    while bit != 0 {
        if rem >= root + bit {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    root
}
