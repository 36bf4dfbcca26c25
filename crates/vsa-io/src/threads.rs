//! Worker threads of a request: the commands that search run in a pool of the requested size.

use crate::error::{IoError, Result};
use crate::input::Input;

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
/// [`check_threads`].
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    let Some(t) = threads else {
        return f();
    };
    check_threads(t)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build()
        .map_err(|e| IoError::Threads {
            threads: t,
            reason: e.to_string(),
        })?
        .install(f)
}
