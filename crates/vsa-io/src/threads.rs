//! Worker threads of a request: the commands that search run in a pool of the requested size.
//!
//! A pool is started the first time a thread count is asked for and kept for the next requests (starting one
//! costs about 100 us and a thread per worker; a loop of batch lines or of Python calls with `threads=2`
//! should not pay it every time). At most [`MAX_POOLS`] sizes are kept; beyond that a pool lives for one
//! request.

use std::sync::{Arc, Mutex};

use rayon::ThreadPool;

use crate::error::{IoError, Result};
use crate::input::Input;

/// Thread counts whose pools are kept.
const MAX_POOLS: usize = 8;

/// The pools started so far, by thread count.
static POOLS: Mutex<Vec<(usize, Arc<ThreadPool>)>> = Mutex::new(Vec::new());

/// A pool of `threads` threads, from the cache or new.
fn pool(threads: usize) -> Result<Arc<ThreadPool>> {
    let mut pools = POOLS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, p)) = pools.iter().find(|(t, _)| *t == threads) {
        return Ok(Arc::clone(p));
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| IoError::Threads {
                threads,
                reason: e.to_string(),
            })?,
    );
    if pools.len() < MAX_POOLS {
        pools.push((threads, Arc::clone(&p)));
    }
    Ok(p)
}

/// Most worker threads a command accepts (`--threads`, `threads=`): beyond it the number is probably a
/// mistake (starting ten thousand threads alone takes seconds).
pub const MAX_THREADS: usize = 1024;

/// Checks that a thread count given by a user is at least 1 and at most [`MAX_THREADS`].
pub fn check_threads(threads: usize) -> Result<()> {
    let message = match threads {
        0 => " must be at least 1".to_string(),
        t if t > MAX_THREADS => {
            format!(" = {t}: more than {MAX_THREADS} worker threads is probably a mistake")
        }
        _ => return Ok(()),
    };
    Err(IoError::Argument {
        input: Input::Threads,
        message,
    })
}

/// Runs `f` in a pool of `threads` worker threads (`None`: the global pool of all cores), after
/// [`check_threads`]; the pool is kept for the next request of the same size.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    let Some(t) = threads else {
        return f();
    };
    check_threads(t)?;
    pool(t)?.install(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pool_runs_the_requested_threads_and_is_kept() {
        let inside = with_threads(Some(3), || Ok(rayon::current_num_threads()));
        assert_eq!(inside.ok(), Some(3));
        let first = pool(3).ok().map(|p| Arc::as_ptr(&p));
        let again = pool(3).ok().map(|p| Arc::as_ptr(&p));
        assert!(first.is_some() && first == again);
        assert!(matches!(
            with_threads(Some(0), || Ok(())),
            Err(IoError::Argument {
                input: Input::Threads,
                ..
            })
        ));
    }
}
