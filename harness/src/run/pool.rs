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

impl<T> Task<T> {
    /// The task named `name` to `end` (s) of cost `cost`; `run` gets the
    /// progress slot and the name.
    pub fn named(
        name: impl Into<String>,
        end: f64,
        cost: f64,
        run: impl FnOnce(&Slot, &str) -> Result<T, HarnessError> + Send + 'static,
    ) -> Task<T> {
        let name = name.into();
        let n = name.clone();
        Task {
            name,
            end_time: end,
            cost,
            run: Box::new(move |slot: &Slot| run(slot, &n)),
        }
    }
}

/// Runs one case named `name` to `end` (s) on a large-stack worker, with
/// progress in `mode`; `run` gets the progress slot and the name.
pub fn run_single<T: Send + 'static>(
    name: &str,
    end: f64,
    mode: progress::Mode,
    run: impl FnOnce(&progress::Slot, &str) -> Result<T, HarnessError> + Send + 'static,
) -> Result<T, HarnessError> {
    let task = Task::named(name, end, 1.0, run);
    run_tasks(vec![task], 1, mode)
        .pop()
        .unwrap_or_else(|| Err(HarnessError::runtime("no result")))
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
/// value needs [`SOLVER_STACK`]; a lighter task may take less). Scoped
/// threads: every worker is joined before this returns, and each returns
/// its own results, so nothing but the queue is shared.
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
    let queue = Mutex::new(order.into_iter().collect::<VecDeque<_>>());
    let workers = threads.clamp(1, n.max(1));
    let mut res: Vec<Option<Result<T, HarnessError>>> = (0..n).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (queue, slots) = (&queue, &slots);
        let mut handles = Vec::new();
        let mut refused = None;
        for w in 0..workers {
            let h = std::thread::Builder::new()
                .name(format!("worker-{w}"))
                .stack_size(stack)
                .spawn_scoped(scope, move || {
                    let mut done = Vec::new();
                    loop {
                        let next = queue.lock().ok().and_then(|mut q| q.pop_front());
                        let Some((k, task)) = next else { break };
                        done.push((k, run_one(task, &slots[k])));
                    }
                    done
                });
            match h {
                Ok(h) => handles.push(h),
                Err(e) => refused = Some(format!("cannot start a worker thread: {e}")),
            }
        }
        progress::watch(slots, mode, || handles.iter().all(|h| h.is_finished()));
        for h in handles {
            // A worker's panics are caught per task (`run_one`).
            if let Ok(done) = h.join() {
                for (k, r) in done {
                    res[k] = Some(r);
                }
            }
        }
        if let Some(why) = refused {
            for r in res.iter_mut().filter(|r| r.is_none()) {
                *r = Some(Err(HarnessError::runtime(why.clone())));
            }
        }
    });
    res.into_iter()
        .enumerate()
        .map(|(k, r)| {
            r.unwrap_or_else(|| Err(HarnessError::runtime(format!("task {k} did not run"))))
        })
        .collect()
}

/// Runs one task; a panic is the task's error, not the worker's end.
fn run_one<T>(task: Task<T>, slot: &Slot) -> Result<T, HarnessError> {
    let name = task.name.clone();
    let run = task.run;
    let r =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(slot))).unwrap_or_else(|_| {
            Err(HarnessError::runtime(format!(
                "{name}: the solver thread panicked"
            )))
        });
    if r.is_err() {
        slot.fail();
    }
    slot.finish();
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(name: &str, cost: f64, run: TaskFn<u32>) -> Task<u32> {
        Task {
            name: name.into(),
            end_time: 1.0,
            cost,
            run,
        }
    }

    /// Results come back in the tasks' order whatever order they ran in;
    /// a panicking task is that task's error and the others still run.
    #[test]
    fn results_keep_their_order_and_a_panic_is_one_error() {
        let mut tasks = Vec::new();
        for k in 0..6u32 {
            tasks.push(task(
                &format!("t{k}"),
                k as f64,
                Box::new(move |_| Ok(10 * k)),
            ));
        }
        tasks.push(task("boom", 100.0, Box::new(|_| panic!("a solver bug"))));
        let r = run_tasks_with_stack(tasks, 3, 1 << 20, progress::Mode::Quiet);
        assert_eq!(r.len(), 7);
        for (k, v) in r.iter().take(6).enumerate() {
            assert_eq!(v.as_ref().ok(), Some(&(10 * k as u32)));
        }
        let e = r[6].as_ref().unwrap_err().to_string();
        assert!(e.contains("boom: the solver thread panicked"), "{e}");
    }
}
