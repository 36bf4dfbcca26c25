//! The `threads=` argument: run parallel work in a pool of that size, or in rayon's global pool.

/// Runs `f` in a rayon pool of `threads` threads (`None`: rayon's global pool, all cores). Results of the
/// library's parallel functions do not depend on the thread count.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T, String> + Send,
) -> Result<T, String> {
    match threads {
        None => f(),
        Some(0) => Err("threads must be at least 1".into()),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| format!("cannot start {t} threads: {e}"))?
            .install(f),
    }
}
