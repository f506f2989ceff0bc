//! The five steps a model goes through (import, connectedness, balance, strength, export), the one
//! the child is at, and the colours each step's analysis gives the model's triangles.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::CurrentModel;
use crate::palette::Srgb;
use crate::schedule::AppSystems;
use bevy::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Step>()
        .init_resource::<StepColours>()
        .add_systems(Update, finish_colouring.in_set(AppSystems::Analyse));
}

/// The step the app is at.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Step {
    #[default]
    Import,
    Connectedness,
    Balance,
    Strength,
    Export,
}

impl Step {
    pub const ALL: [Step; 5] = [Step::Import, Step::Connectedness, Step::Balance, Step::Strength, Step::Export];
    /// The steps that check the model, each with its analysis.
    pub const CHECKS: [Step; 3] = [Step::Connectedness, Step::Balance, Step::Strength];

    pub fn next(self) -> Option<Step> {
        Step::ALL.get(self as usize + 1).copied()
    }

    /// Its name's key in the language files.
    pub fn text_key(self) -> &'static str {
        match self {
            Step::Import => "step_import",
            Step::Connectedness => "step_connectedness",
            Step::Balance => "step_balance",
            Step::Strength => "step_strength",
            Step::Export => "step_export",
        }
    }

    /// The name `--step` takes.
    pub fn key(self) -> &'static str {
        match self {
            Step::Import => "import",
            Step::Connectedness => "connectedness",
            Step::Balance => "balance",
            Step::Strength => "strength",
            Step::Export => "export",
        }
    }
}

impl std::str::FromStr for Step {
    type Err = String;

    fn from_str(s: &str) -> Result<Step, String> {
        Step::ALL.into_iter().find(|step| step.key() == s).ok_or_else(|| {
            let keys: Vec<&str> = Step::ALL.iter().map(|step| step.key()).collect();
            format!("no step '{s}': one of {}", keys.join(", "))
        })
    }
}

/// Only the step shown is analysed (the class report's pictures, one step each: the steps before
/// it approve the model, as the report found, and the steps after it are not shown).
#[derive(Resource)]
pub struct OnlyTheStepShown;

/// A run condition: `step`'s analysis runs, unless another step alone is shown.
pub fn analysed_at(step: Step) -> impl FnMut(Option<Res<OnlyTheStepShown>>, Res<Step>) -> bool + Clone {
    move |only_shown, shown| only_shown.is_none() || *shown == step
}

/// The colours each step's analysis gives the model's triangles, worked out in the background (one
/// a triangle: for a million, more than a frame's work), with the revision they are for; at a step
/// without them the model shows its own colours.
#[derive(Resource, Default)]
pub struct StepColours(HashMap<Step, Background<Arc<Vec<Srgb>>>>);

impl StepColours {
    /// Starts working out `step`'s colours of `revision`, in place of any it was working out.
    pub fn start(
        &mut self,
        step: Step,
        revision: u64,
        threads: AnalysisThreads,
        work: impl FnOnce() -> Vec<Srgb> + Send + 'static,
    ) {
        self.0.entry(step).or_default().start(revision, threads, move || Arc::new(work()));
    }

    /// `step`'s colours, if they are for `revision`.
    pub fn current(&self, step: Step, revision: u64) -> Option<&Arc<Vec<Srgb>>> {
        self.0.get(&step)?.current(revision)
    }

    /// Every step's colours, with the revision each is for.
    pub fn all(&self) -> impl Iterator<Item = (Step, u64, &Arc<Vec<Srgb>>)> {
        self.0.iter().filter_map(|(step, colours)| colours.result.as_ref().map(|(revision, c)| (*step, *revision, c)))
    }

    pub fn busy(&self) -> bool {
        self.0.values().any(Background::busy)
    }
}

fn finish_colouring(current: Option<Res<CurrentModel>>, mut colours: ResMut<StepColours>) {
    let revision = current.map(|c| c.revision());
    for colouring in colours.0.values_mut() {
        colouring.finish(revision);
    }
}
