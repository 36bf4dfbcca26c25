//! The `threads=` argument: run parallel work in a pool of that size, or in rayon's global pool.
//!
//! A pool is started the first time a thread count is asked for and kept for the next calls (starting one
//! costs about 100 us and a thread per worker; a loop calling `optimize(..., threads=2)` should not pay it
//! every time). At most [`MAX_POOLS`] sizes are kept; beyond that a pool lives for one call.

use std::sync::{Arc, Mutex};

use rayon::ThreadPool;

/// Thread counts whose pools are kept.
const MAX_POOLS: usize = 8;

/// The pools started so far, by thread count.
static POOLS: Mutex<Vec<(usize, Arc<ThreadPool>)>> = Mutex::new(Vec::new());

/// A pool of `threads` threads, from the cache or new.
fn pool(threads: usize) -> Result<Arc<ThreadPool>, String> {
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
            .map_err(|e| format!("cannot start {threads} threads: {e}"))?,
    );
    if pools.len() < MAX_POOLS {
        pools.push((threads, Arc::clone(&p)));
    }
    Ok(p)
}

/// Runs `f` in a rayon pool of `threads` threads (`None`: rayon's global pool, all cores). Results of the
/// library's parallel functions do not depend on the thread count.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T, String> + Send,
) -> Result<T, String> {
    match threads {
        None => f(),
        Some(0) => Err("threads must be at least 1".into()),
        Some(t) => {
            vsa_io::check_threads(t).map_err(|e| e.to_string())?;
            pool(t)?.install(f)
        }
    }
}
