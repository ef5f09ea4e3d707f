//! How many worker threads the C calls of one host thread use: by default the library's
//! shared pool (one worker per core); after `cagecast_worker_threads_set(n)` a pool of `n`
//! workers of that host thread's own. A host that runs several calls side by side on its own
//! threads (a crowd of retargets on a thread pool) or that must keep within its own thread
//! budget (Maya's, Houdini's) sets it per thread. Results do not depend on it.

use super::{boundary_on_caller, cagecast_status, failure, CallResult};
use std::cell::RefCell;
use std::sync::Arc;

/// Most workers a host thread may ask for.
const MAX_WORKER_THREADS: u32 = 1024;

thread_local! {
    /// This host thread's own pool and its size, when it asked for one.
    static OWN_POOL: RefCell<Option<(u32, Arc<rayon::ThreadPool>)>> = const { RefCell::new(None) };
}

/// Runs `work` on the calling thread's own pool when it set one (the caller waits), else here
/// (its parallel parts then use the shared pool).
pub(super) fn on_callers_workers<R: Send>(work: impl FnOnce() -> R) -> R {
    match OWN_POOL.with(|own| own.borrow().as_ref().map(|(_, pool)| Arc::clone(pool))) {
        None => work(),
        Some(pool) => {
            let work = WaitedFor(work);
            pool.install(move || work.run())
        }
    }
}

/// Work a caller hands to a worker and waits for.
struct WaitedFor<F>(F);

impl<R, F: FnOnce() -> R> WaitedFor<F> {
    fn run(self) -> R {
        (self.0)()
    }
}

// SAFETY: `ThreadPool::install` blocks the calling thread until the work has run, so everything
// the work borrows from the C call (its raw pointers included) outlives it and is not used by
// the caller meanwhile; the work's own thread-locals (the last error) are set by the caller.
unsafe impl<F> Send for WaitedFor<F> {}

/// Sets how many worker threads the library's calls made from the calling thread use from
/// now on: `count` 1..=1024 a pool of that many workers of this thread's own (1: the call's
/// parallel work runs on one worker), 0 (the default) the library's shared pool with one
/// worker per core. Results are the same for any count. For hosts that run several calls side
/// by side on their own threads (each with `count` 1, they do not compete for the cores) or
/// that must stay within the host's thread budget.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_INVALID_ARGUMENT` (`count` above 1024; the setting is
/// unchanged); `CAGECAST_INTERNAL_ERROR` (the workers could not be started; unchanged).
/// Ownership: no pointers; the workers are the library's, kept until the setting changes or
/// the calling thread exits. Aliasing: none. Thread safety: affects only the calling thread
/// (each thread has its own setting); progress callbacks of its calls then run on its workers.
#[no_mangle]
pub extern "C" fn cagecast_worker_threads_set(count: u32) -> cagecast_status {
    boundary_on_caller(|| set_worker_threads(count))
}

/// The calling thread's setting of `cagecast_worker_threads_set`: 0 (the default, the
/// shared pool) or its own pool's size.
///
/// Statuses: none (cannot fail). Ownership: no pointers. Aliasing: none. Thread safety:
/// reads the calling thread's own setting.
#[no_mangle]
pub extern "C" fn cagecast_worker_threads_get() -> u32 {
    OWN_POOL.with(|own| own.borrow().as_ref().map_or(0, |(count, _)| *count))
}

fn set_worker_threads(count: u32) -> CallResult {
    if count > MAX_WORKER_THREADS {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            format!("{count} worker threads asked for; at most {MAX_WORKER_THREADS} (or 0 for one per core)"),
        ));
    }
    if count == cagecast_worker_threads_get() {
        return Ok(());
    }
    let pool = match count {
        0 => None,
        n => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n as usize)
                .thread_name(|i| format!("cagecast-{i}"))
                .build()
                .map_err(|e| {
                    failure(
                        cagecast_status::CAGECAST_INTERNAL_ERROR,
                        format!("could not start {n} worker threads: {e}"),
                    )
                })?,
        ),
    };
    OWN_POOL.with(|own| *own.borrow_mut() = pool.map(|p| (count, Arc::new(p))));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calls_run_on_the_threads_own_workers_once_it_sets_a_count() {
        let caller = std::thread::current().id();
        let on =
            || on_callers_workers(|| (std::thread::current().id(), rayon::current_num_threads()));
        assert_eq!(on().0, caller, "by default the call runs on the caller");
        assert_eq!(cagecast_worker_threads_set(3), cagecast_status::CAGECAST_OK);
        assert_eq!(cagecast_worker_threads_get(), 3);
        let (worker, threads) = on();
        assert_ne!(worker, caller);
        assert_eq!(threads, 3);
        assert_eq!(cagecast_worker_threads_set(0), cagecast_status::CAGECAST_OK);
        assert_eq!(cagecast_worker_threads_get(), 0);
        assert_eq!(on().0, caller);
    }

    #[test]
    fn too_many_workers_are_refused_and_the_setting_kept() {
        assert_eq!(cagecast_worker_threads_set(2), cagecast_status::CAGECAST_OK);
        assert_eq!(
            cagecast_worker_threads_set(MAX_WORKER_THREADS + 1),
            cagecast_status::CAGECAST_INVALID_ARGUMENT
        );
        assert_eq!(cagecast_worker_threads_get(), 2);
    }

    #[test]
    fn each_thread_has_its_own_setting() {
        assert_eq!(cagecast_worker_threads_set(1), cagecast_status::CAGECAST_OK);
        let other = std::thread::spawn(|| cagecast_worker_threads_get())
            .join()
            .unwrap();
        assert_eq!(other, 0);
        assert_eq!(cagecast_worker_threads_get(), 1);
    }
}
