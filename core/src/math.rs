//! The only transcendental functions the core uses.
//!
//! By default they are `libm`'s, which are the same pure-Rust code on every
//! target; `sqrtf` is correctly rounded (IEEE 754), so results are
//! bit-identical whether it runs as an instruction or in software.
//!
//! With the `micromath` feature `sqrtf`, `sinf` and `cosf` use micromath's
//! approximations instead (faster without an FPU). micromath documents its
//! sqrt as an approximation with about 5 % relative error in the worst case
//! and its sin/cos to about 1e-3 absolute; the feature is for experiments on
//! FPU-less targets and changes every golden digest.

/// Square root (f32).
#[inline(always)]
pub fn sqrtf(x: f32) -> f32 {
    #[cfg(feature = "micromath")]
    {
        micromath::F32Ext::sqrt(x)
    }
    #[cfg(not(feature = "micromath"))]
    {
        libm::sqrtf(x)
    }
}

/// Sine (f32).
#[inline]
pub fn sinf(x: f32) -> f32 {
    #[cfg(feature = "micromath")]
    {
        micromath::F32Ext::sin(x)
    }
    #[cfg(not(feature = "micromath"))]
    {
        libm::sinf(x)
    }
}

/// Cosine (f32).
#[inline]
pub fn cosf(x: f32) -> f32 {
    #[cfg(feature = "micromath")]
    {
        micromath::F32Ext::cos(x)
    }
    #[cfg(not(feature = "micromath"))]
    {
        libm::cosf(x)
    }
}

/// Exponential (f32), for the transducer's low-pass. Always `libm`'s
/// (micromath's `exp` error is not documented).
#[inline]
pub fn expf(x: f32) -> f32 {
    libm::expf(x)
}

/// Nearest integer, halves away from zero (f32): lattice sizes from
/// extents. Always `libm`'s (exact on every target).
#[inline]
pub fn roundf(x: f32) -> f32 {
    libm::roundf(x)
}

/// Square root (f64), used only for the lattice constants.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// Smaller of two f32 (NaN-propagating-free: returns `b` if `a` is NaN).
#[inline(always)]
pub fn minf(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// Larger of two f32.
#[inline(always)]
pub fn maxf(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}
