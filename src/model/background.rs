//! Work on one revision of the model, done on the async compute pool so no frame waits for it:
//! the analyses, the suggested fixes, the strength colours and the export each hold a
//! [`Background`] of their result, start it when the model changes, and keep the result only if it
//! is for the revision still current.

use super::current::CurrentModel;
use bevy::app::{TaskPoolOptions, TaskPoolPlugin};
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile, parallel};
use std::sync::Arc;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<AnalysisThreads>();
}

/// Bevy's task pools, the threads of the async compute and IO pools (where the work in the
/// background runs: the analyses, the autosave's JSON) at a lower priority than the frame's: on
/// two cores the frame would otherwise wait its turn behind them.
pub fn task_pools() -> TaskPoolPlugin {
    let mut options = TaskPoolOptions::default();
    options.async_compute.on_thread_spawn = Some(Arc::new(give_way_to_the_frame));
    options.io.on_thread_spawn = Some(Arc::new(give_way_to_the_frame));
    TaskPoolPlugin { task_pool_options: options }
}

/// Lowers the calling thread's priority by 10 (the threads it starts inherit it). Linux only: there
/// `nice` is a thread's own, elsewhere it would slow the whole app.
fn give_way_to_the_frame() {
    #[cfg(target_os = "linux")]
    // SAFETY: `nice` takes a number and changes only the calling thread's scheduling priority.
    unsafe {
        libc::nice(10);
    }
}

/// The threads the work in the background may spread over: all cores but the one that draws the
/// frames, so a child's model never stutters while it is analysed.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnalysisThreads(pub usize);

impl Default for AnalysisThreads {
    fn default() -> Self {
        AnalysisThreads(parallel::cores().saturating_sub(1).max(1))
    }
}

/// The work in progress, if any, and the latest result with the revision it is for.
#[derive(Resource)]
pub struct Background<T: Send + 'static> {
    running: Option<(u64, Task<T>)>,
    pub result: Option<(u64, T)>,
}

impl<T: Send + 'static> Default for Background<T> {
    fn default() -> Self {
        Self { running: None, result: None }
    }
}

impl<T: Send + 'static> Background<T> {
    /// Work is running: the app shows that it is busy.
    pub fn busy(&self) -> bool {
        self.running.is_some()
    }

    /// Starts `work` for `revision` on at most `threads`. A task still running is dropped, which
    /// cancels it: its model is already stale.
    pub fn start(&mut self, revision: u64, threads: AnalysisThreads, work: impl FnOnce() -> T + Send + 'static) {
        let task = AsyncComputeTaskPool::get().spawn(async move { parallel::with_threads(threads.0, work) });
        self.running = Some((revision, task));
    }

    /// Stops the work running, if any: its result is no longer wanted.
    pub fn stop(&mut self) {
        self.running = None;
    }

    /// Starts one of the core's analyses on the current model and the solid its revision shares.
    pub fn start_on(
        &mut self,
        current: &CurrentModel,
        profile: &PrintProfile,
        threads: AnalysisThreads,
        analyse: fn(&Model, &Solid, &PrintProfile) -> T,
    ) {
        let (model, profile, solid) = (current.shared(), profile.clone(), current.solid().clone());
        self.start(current.revision(), threads, move || analyse(&model, solid.get(&model, &profile), &profile));
    }

    /// Takes a finished result if it is for `current` (dropped if not); true when one was taken.
    pub fn finish(&mut self, current: Option<u64>) -> bool {
        let Some((revision, task)) = self.running.as_mut() else { return false };
        let Some(result) = check_ready(task) else { return false };
        let revision = *revision;
        self.running = None;
        if current != Some(revision) {
            drop_later(result);
            return false;
        }
        if let Some(replaced) = self.result.replace((revision, result)) {
            drop_later(replaced);
        }
        true
    }

    /// The result, if it is for `current`.
    pub fn current(&self, current: u64) -> Option<&T> {
        self.result.as_ref().filter(|(r, _)| *r == current).map(|(_, t)| t)
    }
}

/// Drops `value` on the async compute pool: freeing a million triangles' index, one allocation a
/// node, is more than a frame's work.
pub fn drop_later<T: Send + 'static>(value: T) {
    AsyncComputeTaskPool::get().spawn(async move { drop(value) }).detach();
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::tasks::TaskPool;

    /// Finishes `work` started for revision 1 while `current` is the revision in hand.
    fn finished_while(current: u64) -> Background<u32> {
        AsyncComputeTaskPool::get_or_init(TaskPool::default);
        let mut work = Background::default();
        work.start(1, AnalysisThreads(1), || 7);
        while work.busy() {
            work.finish(Some(current));
            std::thread::yield_now();
        }
        work
    }

    #[test]
    fn a_result_for_a_stale_model_is_dropped() {
        assert!(finished_while(2).result.is_none());
        assert_eq!(finished_while(1).current(1), Some(&7));
    }
}
