//! The progress hook of `optimize`: a callback told how many local searches are done out of how
//! many, for a progress bar. It only observes: results are identical with and without it.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The callback type of a [`ProgressHook`]: `(done, total)`.
pub type ProgressFn = dyn Fn(usize, usize) + Send + Sync;

/// An optional callback `(done, total)` called after every local search of `optimize` (from the
/// worker threads, in completion order). `total` is the current upper bound of the local searches the
/// optimisation will run; it may shrink when the finalists are chosen or the stopping rule fires, and the
/// last call has `done == total`. The default is no callback. Cloning shares the callback; two hooks are
/// equal when they share the same callback (or both have none).
///
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// use std::sync::Arc;
/// use vsa_nullspace::ProgressHook;
/// let calls = Arc::new(AtomicUsize::new(0));
/// let seen = calls.clone();
/// let hook = ProgressHook::new(move |_done, _total| {
///     seen.fetch_add(1, Ordering::Relaxed);
/// });
/// assert!(hook.is_set() && !ProgressHook::default().is_set());
/// # let _ = calls;
/// ```
#[derive(Clone, Default)]
pub struct ProgressHook(Option<Arc<ProgressFn>>);

impl ProgressHook {
    /// A hook calling `f(done, total)`.
    pub fn new(f: impl Fn(usize, usize) + Send + Sync + 'static) -> Self {
        ProgressHook(Some(Arc::new(f)))
    }

    /// Whether a callback is set.
    pub fn is_set(&self) -> bool {
        self.0.is_some()
    }
}

impl fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.is_set() {
            "ProgressHook(set)"
        } else {
            "ProgressHook(none)"
        })
    }
}

impl PartialEq for ProgressHook {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// The counters behind a hook during one optimisation: atomic, so the workers tick without locks or
/// allocation.
#[derive(Debug)]
pub(crate) struct Tracker<'h> {
    hook: &'h ProgressHook,
    done: AtomicUsize,
    total: AtomicUsize,
}

impl<'h> Tracker<'h> {
    /// Counters for `hook`, with `total` local searches planned.
    pub(crate) fn new(hook: &'h ProgressHook, total: usize) -> Self {
        Tracker {
            hook,
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(total),
        }
    }

    /// One more local search is done.
    pub(crate) fn tick(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(f) = &self.hook.0 {
            f(done, self.total.load(Ordering::Relaxed).max(done));
        }
    }

    /// The planned total is now `total` (never below what is done).
    pub(crate) fn set_total(&self, total: usize) {
        self.total.store(total, Ordering::Relaxed);
    }

    /// The end: the total becomes what was done and the hook hears `(done, done)`.
    pub(crate) fn finish(&self) {
        let done = self.done.load(Ordering::Relaxed);
        self.set_total(done);
        if let Some(f) = &self.hook.0 {
            f(done, done);
        }
    }
}
