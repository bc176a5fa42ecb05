//! Where the computations run: without the GIL, on a rayon pool of this process.
//!
//! Not rayon's global pool: a child made by `fork` (multiprocessing's default start method on
//! Linux before Python 3.14) inherits the global pool's bookkeeping but none of its threads,
//! and its first parallel loop would wait for them forever. The bindings' own pool is keyed
//! by process id, so a forked child builds a fresh one on its first call. Its size is
//! rayon's default: `RAYON_NUM_THREADS`, else the number of cores.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex, PoisonError};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::errors::{Failure, Outcome};

/// The pool of the process that made it.
static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// This process's pool, made on first use. Called with the GIL held, so no other Python
/// thread holds the lock when the process forks.
fn pool() -> Outcome<Arc<ThreadPool>> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((owner, pool)) = slot.as_ref() {
        if *owner == pid {
            return Ok(Arc::clone(pool));
        }
    }
    // A parent's pool seen from a forked child: its threads did not survive the fork, so it
    // can be neither used nor shut down (dropping it would signal threads that are not there).
    if let Some(stale) = slot.take() {
        std::mem::forget(stale);
    }
    let pool = ThreadPoolBuilder::new()
        .thread_name(|i| format!("imseg-{i}"))
        .build()
        .map_err(|e| Failure::Internal(format!("cannot start the worker threads: {e}")))?;
    let pool = Arc::new(pool);
    *slot = Some((pid, Arc::clone(&pool)));
    Ok(pool)
}

/// Runs `f` on this process's pool with the GIL released. A panic (a bug: the libraries
/// refuse bad input with errors) becomes a `RuntimeError` instead of PyO3's
/// `PanicException`, which derives from `BaseException` and so would escape the
/// `except Exception` of a loop over many meshes.
pub fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> Outcome<T> + Send) -> PyResult<T> {
    let pool = pool()?;
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(|| pool.install(f))));
    match outcome {
        Ok(result) => Ok(result?),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(PyRuntimeError::new_err(format!(
                "internal error in imseg (please report it with the input): {what}"
            )))
        }
    }
}
