//! Where a check's time goes (`check --timings`): [`stage`] times a piece of work when the thread
//! it runs on is inside [`recording`]; the threads [`crate::parallel`] starts carry the recording
//! on. Outside a recording a stage costs a thread-local read.
//!
//! ```
//! use printready_core::timing::{recording, stage};
//!
//! let (sum, stages) = recording(|| stage("adding", || 1 + 1));
//! assert_eq!(sum, 2);
//! assert_eq!(stages[0].0, "adding");
//! ```

use std::cell::RefCell;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

thread_local! {
    static RECORDING: RefCell<Option<Recording>> = const { RefCell::new(None) };
}

/// The stages timed so far, shared by the threads of one recording.
#[derive(Clone, Default)]
pub struct Recording(Arc<Mutex<Vec<(&'static str, Duration)>>>);

/// Runs `work` timing the stages in it; what it returned and each stage's time, in the order the
/// stages ended (a stage timed on several threads at once appears once per thread).
pub fn recording<R>(work: impl FnOnce() -> R) -> (R, Vec<(&'static str, Duration)>) {
    let recording = Recording::default();
    let result = with(Some(recording.clone()), work);
    let stages = std::mem::take(&mut *recording.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner()));
    (result, stages)
}

/// The recording this thread is in, for a thread it starts to go on with ([`with`]).
pub fn current() -> Option<Recording> {
    RECORDING.with(|r| r.borrow().clone())
}

/// Runs `work` in `recording` (or in none).
pub fn with<R>(recording: Option<Recording>, work: impl FnOnce() -> R) -> R {
    let before = RECORDING.replace(recording);
    let result = work();
    RECORDING.set(before);
    result
}

/// `work`, timed as `name` when this thread is recording. The stages inside it (the analyses the
/// suggestions run again, say) are its time, not timed again.
pub fn stage<R>(name: &'static str, work: impl FnOnce() -> R) -> R {
    let Some(recording) = current() else { return work() };
    let start = Instant::now();
    let result = with(None, work);
    recording.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push((name, start.elapsed()));
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_on_the_threads_a_recording_starts_are_recorded_and_none_outside_it_or_within_another() {
        let outside = stage("outside", || 0);
        let (_, stages) = recording(|| {
            crate::parallel::map(&[1, 2, 3], |x| stage("on a thread", || x * 2));
            stage("after", || stage("inside", || outside))
        });
        let names: Vec<&str> = stages.iter().map(|(name, _)| *name).collect();
        assert_eq!(names, ["on a thread", "on a thread", "on a thread", "after"], "a stage within one is its time");
        assert!(current().is_none(), "the recording ends with its work");
    }
}
