//! The optional second thread of the PPE products (feature `parallel`,
//! which needs `std`; off by default and on every embedded target).
//!
//! A product's row loop is cut at a fixed row, `n / 2`, and the two halves
//! run on two threads; each row is computed by the same code, in the same
//! order, whichever thread runs it, so the result is bit for bit the serial
//! one (the regression's golden digests are checked with the feature on).
//! Without the feature, or below [`MIN_ROWS`] rows, the loop runs whole on
//! the caller's thread.

use core::ops::Range;

/// Fewest rows for which a second thread is started: below, starting it
/// costs more than half the loop.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
pub const MIN_ROWS: usize = 2048;

/// The row at which `0..n` is cut.
#[inline]
pub fn cut(n: usize) -> usize {
    n / 2
}

/// Runs `f(rows, out)` on `out`'s two halves, rows `0..cut` and `cut..n`
/// (`n = out.len()`), each half getting its own part of `out`, on two
/// threads; serially, `f(0..n, out)` once.
#[inline]
pub fn halves<T, F>(out: &mut [T], f: F)
where
    T: Send,
    F: Fn(Range<usize>, &mut [T]) + Sync,
{
    let n = out.len();
    #[cfg(feature = "parallel")]
    if n >= MIN_ROWS {
        let m = cut(n);
        let (a, b) = out.split_at_mut(m);
        let f = &f;
        std::thread::scope(|s| {
            s.spawn(move || f(m..n, b));
            f(0..m, a);
        });
        return;
    }
    // One call over all rows: the loop the compiler sees is the serial one.
    f(0..n, out);
}

/// [`halves`] over two outputs of the same length, cut at the same row.
#[inline]
pub fn halves2<T, F>(out1: &mut [T], out2: &mut [T], f: F)
where
    T: Send,
    F: Fn(Range<usize>, &mut [T], &mut [T]) + Sync,
{
    let n = out1.len().min(out2.len());
    #[cfg(feature = "parallel")]
    if n >= MIN_ROWS {
        let m = cut(n);
        let (a1, b1) = out1[..n].split_at_mut(m);
        let (a2, b2) = out2[..n].split_at_mut(m);
        let f = &f;
        std::thread::scope(|s| {
            s.spawn(move || f(m..n, b1, b2));
            f(0..m, a1, a2);
        });
        return;
    }
    f(0..n, &mut out1[..n], &mut out2[..n]);
}
