//! The step gate: whether each step approves the current revision, and the one place the step the
//! child is at changes. The next step opens only when every step before it approves the model;
//! going back is always allowed; a step that stops approving (after an undo, or when Blocks saves
//! a broken version) takes the child back to it; another model starts at the import.

use super::balance::analysis::BalanceAnalysis;
use super::connectedness::ConnectednessAnalysis;
use super::step::Step;
use super::strength::analysis::StrengthAnalysis;
use crate::model::current::{CurrentModel, ModelOpened};
use crate::model::load::LoadStatus;
use crate::schedule::AppSystems;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::path::PathBuf;

pub(super) fn plugin(app: &mut App) {
    app.add_message::<GoTo>()
        .init_resource::<StartStep>()
        .add_systems(Update, (start_over, go_to_step, follow_verdicts).chain().in_set(AppSystems::Step));
}

/// Asks to go to a step: granted when every step before it approves the current model.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct GoTo(pub Step);

/// The step another model starts at: the import, or, for the class report's pictures taken in one
/// launch, the step each is shown at.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StartStep(pub Step);

/// Whether each step approves the current model: `None` while it is still being analysed.
#[derive(SystemParam)]
pub struct Verdicts<'w> {
    current: Option<Res<'w, CurrentModel>>,
    status: Res<'w, LoadStatus>,
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    strength: Res<'w, StrengthAnalysis>,
}

impl Verdicts<'_> {
    pub fn of(&self, step: Step) -> Option<bool> {
        let revision = self.current.as_ref()?.revision();
        match step {
            Step::Import => Some(matches!(*self.status, LoadStatus::Loaded { .. })),
            Step::Connectedness => self.connectedness.current(revision).map(|c| c.approved),
            Step::Balance => self.balance.current(revision).map(|b| b.approved),
            Step::Strength => self.strength.current(revision).map(|s| s.approved),
            Step::Export => self.all_checks(),
        }
    }

    /// The three checks together: rejected when one rejects, approved when all approve, `None`
    /// while one is still being analysed.
    fn all_checks(&self) -> Option<bool> {
        let checks = Step::CHECKS.map(|step| self.of(step));
        if checks.contains(&Some(false)) {
            Some(false)
        } else {
            checks.into_iter().collect::<Option<Vec<bool>>>().map(|_| true)
        }
    }

    /// Every step before `step` approves the model.
    pub fn open(&self, step: Step) -> bool {
        Step::ALL.iter().take_while(|s| **s < step).all(|s| self.of(*s) == Some(true))
    }
}

/// Another model starts at the import (or the step asked for); the same file opened again (saved
/// anew) keeps its step.
fn start_over(
    mut opened: MessageReader<ModelOpened>,
    mut step: ResMut<Step>,
    start: Res<StartStep>,
    mut last: Local<Option<PathBuf>>,
) {
    for ModelOpened { path, .. } in opened.read() {
        if last.as_ref().is_some_and(|l| l != path) {
            *step = start.0;
        }
        *last = Some(path.clone());
    }
}

fn go_to_step(mut requests: MessageReader<GoTo>, mut step: ResMut<Step>, verdicts: Verdicts) {
    for GoTo(wanted) in requests.read() {
        // Going back is always allowed; going on only past approved steps.
        if *wanted <= *step || verdicts.open(*wanted) {
            *step = *wanted;
        }
    }
}

/// Back to the first check before the child's step that rejects the current model. The import's
/// verdict is the last load's: a file that cannot be read keeps the model in hand, and its step.
fn follow_verdicts(mut step: ResMut<Step>, verdicts: Verdicts) {
    let rejecting =
        Step::CHECKS.into_iter().filter(|check| *check < *step).find(|check| verdicts.of(*check) == Some(false));
    if let Some(check) = rejecting {
        *step = check;
    }
}
