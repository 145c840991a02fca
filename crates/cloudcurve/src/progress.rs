//! Progress reporting of the long stages, for progress bars in front ends.
//!
//! The library never prints; a caller that wants a progress bar passes an implementation of
//! [`Progress`] to [`crate::reconstruct::reconstruct_with`] (the command line draws indicatif
//! bars on standard error with it).

/// Receives the progress of the long stages. Every method has an empty default.
///
/// Calls come from worker threads, hence `Sync`; [`Progress::advance`] is called about once
/// per thousand points, so an implementation may take a lock.
pub trait Progress: Sync {
    /// A stage named `stage` starts with `total` units of work (points, for the thinning; 1
    /// for a stage that reports only its end: the outlier step, the pilot run, an EMST).
    fn start(&self, stage: &str, total: u64) {
        let _ = (stage, total);
    }
    /// A stage named `stage` starts with `total` bytes to read (0 when unknown, as for
    /// standard input); [`Progress::advance`] then counts bytes. By default the same as
    /// [`Progress::start`].
    fn start_bytes(&self, stage: &str, total: u64) {
        self.start(stage, total);
    }
    /// `done` more units of the current stage are finished.
    fn advance(&self, done: u64) {
        let _ = done;
    }
    /// The current stage is finished.
    fn finish(&self) {}
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

/// How many points a worker processes between two [`Progress::advance`] calls.
pub(crate) const PROGRESS_CHUNK: usize = 1024;
