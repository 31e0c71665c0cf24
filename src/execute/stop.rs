use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Asks runs to stop at their next sample. Cloned handles share one flag: the command line sets
/// it from its signal handler (Ctrl-C, SIGTERM, SIGHUP), the executor reads it between samples.
#[derive(Debug, Clone, Default)]
pub struct StopFlag(Arc<AtomicBool>);

impl StopFlag {
    pub fn new() -> StopFlag {
        StopFlag::default()
    }

    pub fn request(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    pub fn requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
