//! Running one analysis in the background: each analysis plugin holds an [`Analysis`] of its
//! result type, starts it on the async compute pool on every `ModelChanged`, and takes the result
//! only if it is for the model still current.

use crate::balance::BalanceAnalysis;
use crate::connectedness::ConnectednessAnalysis;
use crate::model::CurrentModel;
use crate::strength::StrengthAnalysis;
use crate::suggestions::SuggestionsAnalysis;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use printready_core::solid::Solid;
use printready_core::{Model, PrintProfile};

/// The analysis in progress, if any, and the latest result with the revision it is for.
#[derive(Resource)]
pub struct Analysis<T: Send + 'static> {
    running: Option<(u64, Task<T>)>,
    pub result: Option<(u64, T)>,
}

impl<T: Send + 'static> Default for Analysis<T> {
    fn default() -> Self {
        Self { running: None, result: None }
    }
}

impl<T: Send + 'static> Analysis<T> {
    /// An analysis is running: the app shows that it is busy.
    pub fn busy(&self) -> bool {
        self.running.is_some()
    }

    /// Starts `work` for `revision`. A task still running is dropped, which cancels it: its model
    /// is already stale.
    pub fn start(&mut self, revision: u64, work: impl FnOnce() -> T + Send + 'static) {
        self.running = Some((revision, AsyncComputeTaskPool::get().spawn(async move { work() })));
    }

    /// Starts one of the core's analyses on the current model and the solid its revision shares.
    pub fn start_on(
        &mut self,
        current: &CurrentModel,
        profile: &PrintProfile,
        analyse: fn(&Model, &Solid, &PrintProfile) -> T,
    ) {
        let (model, profile, solid) = (current.model.clone(), profile.clone(), current.solid.clone());
        self.start(current.revision, move || analyse(&model, solid.get(&model, &profile), &profile));
    }

    /// Takes a finished result if it is for `current` (dropped if not); true when one was taken.
    pub fn finish(&mut self, current: Option<u64>) -> bool {
        let Some((revision, task)) = self.running.as_mut() else { return false };
        let Some(result) = check_ready(task) else { return false };
        let revision = *revision;
        self.running = None;
        if current != Some(revision) {
            return false;
        }
        self.result = Some((revision, result));
        true
    }

    /// The result, if it is for `current`.
    pub fn current(&self, current: u64) -> Option<&T> {
        self.result.as_ref().filter(|(r, _)| *r == current).map(|(_, t)| t)
    }
}

/// Whether any analysis of the model is still running.
#[derive(SystemParam)]
pub struct AnalysesRunning<'w> {
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    strength: Res<'w, StrengthAnalysis>,
    suggestions: Res<'w, SuggestionsAnalysis>,
}

impl AnalysesRunning<'_> {
    pub fn any(&self) -> bool {
        self.connectedness.busy() || self.balance.busy() || self.strength.busy() || self.suggestions.busy()
    }
}
