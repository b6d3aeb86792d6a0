//! The optional second thread of the step's row loops (feature `parallel`,
//! which needs `std`; off by default and on every embedded target).
//!
//! The PPE products (the Laplacian, the projection's two gathers) and the
//! number density and surface test cut their rows into [`CHUNKS`] pieces
//! that the two threads take in turn ([`chunked`]; the products' pieces
//! hold equal slots, the density pass takes the last matrix's). The
//! assembly and the projection's coefficient cache (whose variable-length
//! rows are built in two runs of slots and joined, see `Csr::build`) and
//! the pressure gradient of the correction are cut in two halves (the
//! assembly where the last matrix's slots were halved, the others at
//! `n / 2`). Each row is computed by the same code, in the same order,
//! whichever thread runs it, so the result is bit for bit the serial one
//! (the regression's golden digests are checked with the feature on). The
//! coarse level's Galerkin entries are listed in two halves of the coarse
//! rows (each entry's terms come in the same order, see
//! [`crate::ppe::CoarseEntries`]). Other sums across rows (dot products, the
//! body forces, the coarse level's factor and solves) stay on one thread,
//! in their order.
//! Without the feature, or below [`MIN_ROWS`] rows, each loop runs whole on
//! the caller's thread.
//!
//! The second thread is one persistent worker per process ([`pool`]),
//! started at the first split loop: handing it a half costs an atomic store
//! and a short spin, not a thread's start (some 20-50 us, which a product
//! of 0.2-0.5 ms could not pay back).

use core::ops::Range;

/// Fewest rows for which a second thread is started: below, starting it
/// costs more than half the loop.
pub const MIN_ROWS: usize = 2048;

/// The row at which `0..n` is cut.
#[inline]
pub fn cut(n: usize) -> usize {
    n / 2
}

/// Whether loops over `n` rows are cut in two: the feature is on and `n`
/// reaches [`MIN_ROWS`].
#[inline]
pub const fn splits(n: usize) -> bool {
    cfg!(feature = "parallel") && n >= MIN_ROWS
}

/// Per-row outputs that [`halves`] cuts at one row: a slice, or a tuple of
/// slices cut at the same row.
pub trait Outputs: Sized + Send {
    /// Rows of the shortest output.
    fn rows(&self) -> usize;
    /// Rows `0..m` and `m..`.
    fn cut_at(self, m: usize) -> (Self, Self);
    /// Rows `0..n` only.
    fn first(self, n: usize) -> Self {
        self.cut_at(n).0
    }
}

impl<T: Send> Outputs for &mut [T] {
    #[inline]
    fn rows(&self) -> usize {
        self.len()
    }
    #[inline]
    fn cut_at(self, m: usize) -> (Self, Self) {
        self.split_at_mut(m)
    }
}

impl<A: Outputs, B: Outputs> Outputs for (A, B) {
    #[inline]
    fn rows(&self) -> usize {
        self.0.rows().min(self.1.rows())
    }
    #[inline]
    fn cut_at(self, m: usize) -> (Self, Self) {
        let (a0, a1) = self.0.cut_at(m);
        let (b0, b1) = self.1.cut_at(m);
        ((a0, b0), (a1, b1))
    }
}

impl<A: Outputs, B: Outputs, C: Outputs> Outputs for (A, B, C) {
    #[inline]
    fn rows(&self) -> usize {
        self.0.rows().min(self.1.rows()).min(self.2.rows())
    }
    #[inline]
    fn cut_at(self, m: usize) -> (Self, Self) {
        let (a0, a1) = self.0.cut_at(m);
        let (b0, b1) = self.1.cut_at(m);
        let (c0, c1) = self.2.cut_at(m);
        ((a0, b0, c0), (a1, b1, c1))
    }
}

/// Runs `f(rows, out)` on the two halves of `out` (a slice or a tuple of
/// slices, see [`Outputs`]), rows `0..cut` and `cut..n` with `n` the
/// shortest output's length, each half getting its own part of every
/// output, on two threads; serially, `f(0..n, out)` once.
#[inline]
pub fn halves<O, F>(out: O, f: F)
where
    O: Outputs,
    F: Fn(Range<usize>, O) + Sync,
{
    let n = out.rows();
    let out = out.first(n);
    if splits(n) {
        let m = cut(n);
        let (a, b) = out.cut_at(m);
        let f = &f;
        both(move || f(0..m, a), move || f(m..n, b));
        return;
    }
    // One call over all rows: the loop the compiler sees is the serial one.
    f(0..n, out);
}

/// Most pieces [`Cuts`] cut a loop into.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
pub const CHUNKS: usize = 16;

/// Where a loop over rows stored one after the other in slots is cut into
/// pieces of about equal slots (a product's work is its entries): piece
/// `k` is rows `at[k].0 .. at[k + 1].0`, its first row's header at slot
/// `at[k].1`. [`chunked`] hands the pieces to the two threads as they
/// finish the last, so that costlier rows do not hold the other thread
/// back. Moves no bit: each row is computed the same way whichever thread
/// runs it. Without the feature it is empty (nothing is cut on the
/// embedded targets, and it costs them no stack).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuts {
    #[cfg(feature = "parallel")]
    at: [(usize, usize); CHUNKS + 1],
    #[cfg(feature = "parallel")]
    pieces: usize,
}

impl Cuts {
    /// One piece of `rows` rows (serial loops).
    pub const fn whole(rows: usize) -> Self {
        #[cfg(feature = "parallel")]
        {
            let mut at = [(0, 0); CHUNKS + 1];
            at[1] = (rows, 0);
            Cuts { at, pieces: 1 }
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = rows;
            Cuts {}
        }
    }

    /// `rows` rows in [`CHUNKS`] pieces of as many rows (loops whose rows
    /// cost about the same).
    pub fn even(rows: usize) -> Self {
        Self::by_slots(rows, rows, |s| s + 1)
    }

    /// `rows` rows in [`CHUNKS`] pieces of about `total / CHUNKS` slots
    /// each; `next(s)` is the slot after the row whose header is at `s`.
    /// Loops that are not cut ([`splits`]) get one piece.
    pub fn by_slots(rows: usize, total: usize, next: impl Fn(usize) -> usize) -> Self {
        if !splits(rows) {
            return Self::whole(rows);
        }
        #[cfg(feature = "parallel")]
        {
            let mut cuts = Self::whole(rows);
            let (mut r, mut s) = (0usize, 0usize);
            for k in 1..CHUNKS {
                while r < rows && s * CHUNKS < k * total {
                    s = next(s);
                    r += 1;
                }
                cuts.at[k] = (r, s);
            }
            cuts.at[CHUNKS] = (rows, total);
            cuts.pieces = CHUNKS;
            cuts
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = (total, next);
            Self::whole(rows)
        }
    }

    /// How many pieces.
    #[cfg(test)]
    pub fn pieces(&self) -> usize {
        #[cfg(feature = "parallel")]
        {
            self.pieces
        }
        #[cfg(not(feature = "parallel"))]
        {
            1
        }
    }

    /// The row with about half the slots before it (the first row of
    /// piece `CHUNKS / 2`), when cut in pieces.
    pub fn middle(&self) -> Option<usize> {
        #[cfg(feature = "parallel")]
        if self.pieces == CHUNKS {
            return Some(self.at[CHUNKS / 2].0);
        }
        None
    }
}

/// Runs `f(rows, slot, out)` on the pieces of `out` that `cuts` gives
/// (`slot`: where the piece's first row is stored), taken in turn by the
/// two threads with the feature and `n` at least [`MIN_ROWS`] rows (`n`:
/// the shortest output's length; pieces are kept within it); else
/// `f(0..n, 0, out)` once.
#[inline]
pub fn chunked<O, F>(out: O, cuts: &Cuts, f: F)
where
    O: Outputs,
    F: Fn(Range<usize>, usize, O) + Sync,
{
    let n = out.rows();
    let out = out.first(n);
    #[cfg(feature = "parallel")]
    if splits(n) && cuts.pieces > 1 {
        use std::sync::atomic::{AtomicUsize, Ordering};
        use std::sync::Mutex;
        // The last piece runs to `n`, whatever rows the cuts were made for.
        let row = |k: usize| {
            if k >= cuts.pieces {
                n
            } else {
                cuts.at[k].0.min(n)
            }
        };
        let mut pieces: [Mutex<Option<O>>; CHUNKS] = core::array::from_fn(|_| Mutex::new(None));
        let mut rest = Some(out);
        for (k, piece) in pieces.iter_mut().enumerate().take(cuts.pieces) {
            if let Some(r) = rest.take() {
                let (a, b) = r.cut_at(row(k + 1) - row(k));
                *piece.get_mut().unwrap_or_else(|e| e.into_inner()) = Some(a);
                rest = Some(b);
            }
        }
        let next = AtomicUsize::new(0);
        let run = || loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            if k >= cuts.pieces {
                break;
            }
            let taken = pieces[k].lock().unwrap_or_else(|e| e.into_inner()).take();
            if let Some(o) = taken {
                f(row(k)..row(k + 1), cuts.at[k].1, o);
            }
        };
        pool::join(run, run);
        return;
    }
    let _ = cuts;
    f(0..n, 0, out);
}

/// Runs `a` on the calling thread and `b` on the worker with the feature
/// (else `a` then `b`), and returns both results.
#[inline]
pub fn both<RA, RB, A, B>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA,
    B: FnOnce() -> RB + Send,
    RB: Send,
{
    #[cfg(feature = "parallel")]
    {
        let mut rb = None;
        let slot = &mut rb;
        let mut ra = None;
        pool::join(|| ra = Some(a()), move || *slot = Some(b()));
        // `join` returns only once both have run (a panic is resumed there).
        match (ra, rb) {
            (Some(ra), Some(rb)) => (ra, rb),
            _ => unreachable!("pool::join ran both halves"),
        }
    }
    #[cfg(not(feature = "parallel"))]
    {
        let ra = a();
        (ra, b())
    }
}

#[cfg(feature = "parallel")]
#[allow(unsafe_code)]
pub mod pool {
    //! One persistent worker thread that runs the second half of each
    //! product ([`join`]).
    //!
    //! The worker waits for a job by spinning on an epoch counter (a
    //! product follows the last within microseconds during a solve), then
    //! sleeps on a condition variable after [`SPIN`] idle rounds (between
    //! steps, while the harness writes its outputs). The job is a borrowed
    //! closure whose lifetime is erased to hand it over; [`join`] does not
    //! return, nor unwind, before the worker has finished it, which is what
    //! makes that sound.

    use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
    use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
    use std::sync::{Condvar, Mutex, OnceLock};

    /// Idle rounds of the worker's spin before it sleeps.
    const SPIN: u32 = 1 << 16;

    /// A job: a borrowed `FnMut() + Send`, its lifetime erased.
    #[derive(Clone, Copy)]
    struct Job(*mut (dyn FnMut() + Send + 'static));
    // SAFETY: the closure is `Send`; `join` keeps it alive and untouched
    // until the worker is done with it, so the worker's access is exclusive.
    unsafe impl Send for Job {}

    struct Pool {
        /// Held by the [`join`] that uses the worker: a second caller (two
        /// cases run on two threads of the harness) runs its halves itself.
        busy: Mutex<()>,
        /// The job of the current epoch.
        job: Mutex<Option<Job>>,
        /// Bumped for each job; the worker runs it once.
        posted: AtomicU64,
        /// The last epoch the worker finished.
        done: AtomicU64,
        /// Whether the job of `done` panicked.
        panicked: AtomicBool,
        /// The worker sleeps here when idle.
        wake: Condvar,
        sleeping: Mutex<bool>,
    }

    fn pool() -> &'static Pool {
        static POOL: OnceLock<&'static Pool> = OnceLock::new();
        POOL.get_or_init(|| {
            let p: &'static Pool = std::boxed::Box::leak(std::boxed::Box::new(Pool {
                busy: Mutex::new(()),
                job: Mutex::new(None),
                posted: AtomicU64::new(0),
                done: AtomicU64::new(0),
                panicked: AtomicBool::new(false),
                wake: Condvar::new(),
                sleeping: Mutex::new(false),
            }));
            std::thread::Builder::new()
                .name("mps-par".into())
                .spawn(move || worker(p))
                .expect("the parallel feature's worker thread starts");
            p
        })
    }

    fn worker(p: &'static Pool) {
        let mut seen = 0u64;
        loop {
            let mut idle = 0u32;
            while p.posted.load(Ordering::Acquire) == seen {
                idle += 1;
                if idle < SPIN {
                    core::hint::spin_loop();
                    continue;
                }
                let mut sleeping = p.sleeping.lock().unwrap_or_else(|e| e.into_inner());
                *sleeping = true;
                while p.posted.load(Ordering::Acquire) == seen {
                    sleeping = p.wake.wait(sleeping).unwrap_or_else(|e| e.into_inner());
                }
                *sleeping = false;
                idle = 0;
            }
            seen = p.posted.load(Ordering::Acquire);
            let job = *p.job.lock().unwrap_or_else(|e| e.into_inner());
            let mut failed = false;
            if let Some(Job(f)) = job {
                // SAFETY: `join` keeps the closure alive, and leaves it to
                // this thread alone, until `done` reaches this epoch.
                let f = unsafe { &mut *f };
                failed = catch_unwind(AssertUnwindSafe(f)).is_err();
            }
            p.panicked.store(failed, Ordering::Relaxed);
            p.done.store(seen, Ordering::Release);
        }
    }

    /// Runs `a` on the calling thread and `b` on the worker, and returns
    /// when both are done (a panic in either is resumed here, after both).
    /// Products are not nested; while one caller has the worker, another
    /// runs both halves itself (the same bits).
    pub fn join(a: impl FnOnce(), b: impl FnOnce() + Send) {
        let p = pool();
        let Ok(_busy) = p.busy.try_lock() else {
            // The worker serves another caller: the same halves, in turn.
            a();
            b();
            return;
        };
        let mut b = Some(b);
        let mut call = move || {
            if let Some(b) = b.take() {
                b()
            }
        };
        let call: &mut (dyn FnMut() + Send) = &mut call;
        // SAFETY: only the lifetime is erased; the wait below does not let
        // this frame end (nor touch `call`) before the worker is done.
        let job = Job(unsafe {
            core::mem::transmute::<&mut (dyn FnMut() + Send), &'static mut (dyn FnMut() + Send)>(
                call,
            )
        });
        *p.job.lock().unwrap_or_else(|e| e.into_inner()) = Some(job);
        let epoch = p.posted.fetch_add(1, Ordering::AcqRel) + 1;
        if *p.sleeping.lock().unwrap_or_else(|e| e.into_inner()) {
            p.wake.notify_one();
        }
        let mine = catch_unwind(AssertUnwindSafe(a));
        while p.done.load(Ordering::Acquire) != epoch {
            core::hint::spin_loop();
        }
        if let Err(e) = mine {
            resume_unwind(e);
        }
        if p.panicked.load(Ordering::Relaxed) {
            panic!("a split loop's second half panicked on the parallel feature's worker");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec;
    use std::vec::Vec;

    /// [`chunked`] runs every row once, from the slot where it is stored,
    /// for rows of 1 to 7 slots cut by their slots, and its last piece runs
    /// to the output's end when the cuts were made for fewer rows.
    #[test]
    fn chunked_runs_each_row_once_from_its_slot() {
        const R: usize = 5000;
        let mut starts: Vec<usize> = vec![0usize; R + 1];
        for i in 0..R {
            starts[i + 1] = starts[i] + 1 + (i * 5) % 7;
        }
        let next = |s: usize| starts[starts.partition_point(|&x| x <= s)];
        for (rows, made_for) in [(R, R), (R, R - 700)] {
            let cuts = Cuts::by_slots(made_for, starts[made_for], next);
            let pieces = if splits(made_for) { CHUNKS } else { 1 };
            assert_eq!(cuts.pieces(), pieces);
            #[cfg(feature = "parallel")]
            assert!(cuts.at[..=pieces].windows(2).all(|w| w[0].0 <= w[1].0));
            let mut out = vec![usize::MAX; rows];
            chunked(&mut out[..], &cuts, |rows, slot, o| {
                let mut s = slot;
                for (k, i) in rows.enumerate() {
                    // A piece's first slot is its row's only for the rows
                    // the cuts were made for.
                    if i < made_for {
                        assert_eq!(s, starts[i], "row {i}");
                    }
                    o[k] = i;
                    s = starts[i + 1];
                }
            });
            assert!(out.iter().enumerate().all(|(i, &v)| v == i));
        }
    }
}
