//! A pool of large-stack worker threads for whole runs: parallelism lives
//! here, across cases; each case runs single-threaded and deterministic.

use crate::error::HarnessError;
use crate::output::progress::{self, Slot};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// Stack of the threads that own a solver (the plate solver is ~4.7 MB).
pub const SOLVER_STACK: usize = 256 << 20;

/// The work of one task.
pub type TaskFn<T> = Box<dyn FnOnce(&Slot) -> Result<T, HarnessError> + Send>;

/// One run for [`run_tasks`].
pub struct Task<T> {
    /// Name (progress lines).
    pub name: String,
    /// Simulated end time (s), for the progress display.
    pub end_time: f64,
    /// Estimated cost (any unit): costlier tasks start first.
    pub cost: f64,
    /// The work.
    pub run: TaskFn<T>,
}

/// Runs `tasks` on up to `threads` large-stack workers (costliest first),
/// with progress in `mode`; results come back in the tasks' order.
pub fn run_tasks<T: Send + 'static>(
    tasks: Vec<Task<T>>,
    threads: usize,
    mode: progress::Mode,
) -> Vec<Result<T, HarnessError>> {
    run_tasks_with_stack(tasks, threads, SOLVER_STACK, mode)
}

/// [`run_tasks`] on workers with `stack` bytes of stack each (a solver by
/// value needs [`SOLVER_STACK`]; a lighter task may take less).
pub fn run_tasks_with_stack<T: Send + 'static>(
    tasks: Vec<Task<T>>,
    threads: usize,
    stack: usize,
    mode: progress::Mode,
) -> Vec<Result<T, HarnessError>> {
    let n = tasks.len();
    let slots: Vec<Arc<Slot>> = tasks
        .iter()
        .map(|t| Slot::new(&t.name, t.end_time))
        .collect();
    let mut order: Vec<(usize, Task<T>)> = tasks.into_iter().enumerate().collect();
    // Stable: equal costs keep their order.
    order.sort_by(|a, b| {
        b.1.cost
            .partial_cmp(&a.1.cost)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let queue: Arc<Mutex<VecDeque<(usize, Task<T>)>>> =
        Arc::new(Mutex::new(order.into_iter().collect()));
    let results: Arc<Mutex<Vec<Option<Result<T, HarnessError>>>>> =
        Arc::new(Mutex::new((0..n).map(|_| None).collect()));
    let workers = threads.clamp(1, n.max(1));
    let mut handles = Vec::new();
    for w in 0..workers {
        let (queue, res_w, slots) = (queue.clone(), results.clone(), slots.clone());
        let h = std::thread::Builder::new()
            .name(format!("worker-{w}"))
            .stack_size(stack)
            .spawn(move || loop {
                let next = queue.lock().ok().and_then(|mut q| q.pop_front());
                let Some((k, task)) = next else { break };
                let name = task.name.clone();
                let slot = slots[k].clone();
                let run = task.run;
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&slot)))
                    .unwrap_or_else(|_| {
                        Err(HarnessError::runtime(format!(
                            "{name}: the solver thread panicked"
                        )))
                    });
                if r.is_err() {
                    slot.fail();
                }
                slot.finish();
                if let Ok(mut res) = res_w.lock() {
                    res[k] = Some(r);
                }
            });
        match h {
            Ok(h) => handles.push(h),
            Err(e) => {
                if let Ok(mut res) = results.lock() {
                    for r in res.iter_mut().filter(|r| r.is_none()) {
                        *r = Some(Err(HarnessError::runtime(format!(
                            "cannot start a worker thread: {e}"
                        ))));
                    }
                }
            }
        }
    }
    progress::watch(&slots, mode, || handles.iter().all(|h| h.is_finished()));
    for h in handles {
        let _ = h.join();
    }
    let mut res = results
        .lock()
        .map(|mut r| std::mem::take(&mut *r))
        .unwrap_or_default();
    res.resize_with(n, || None);
    res.into_iter()
        .enumerate()
        .map(|(k, r)| {
            r.unwrap_or_else(|| Err(HarnessError::runtime(format!("task {k} did not run"))))
        })
        .collect()
}
