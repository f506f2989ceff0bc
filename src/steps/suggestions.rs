//! The suggested fixes: once the three analyses of the current revision are in, the core's
//! suggested fixes are worked out in the background (each is tried on a copy of the model), and
//! the panel offers them as one-click buttons.

use super::balance::analysis::BalanceAnalysis;
use super::connectedness::ConnectednessAnalysis;
use super::strength::analysis::StrengthAnalysis;
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::edit::suggestions::{Suggestion, suggest};

pub type SuggestionsAnalysis = Background<Vec<Suggestion>>;

/// Nothing shows the suggested fixes (the model alone, as in the class report's pictures), so
/// none are worked out.
#[derive(Resource)]
pub struct NoSuggestions;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<SuggestionsAnalysis>().add_systems(
        Update,
        (start_suggesting.run_if(not(resource_exists::<NoSuggestions>)), finish_suggesting)
            .chain()
            .in_set(AppSystems::Analyse),
    );
}

fn start_suggesting(
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    connectedness: Res<ConnectednessAnalysis>,
    balance: Res<BalanceAnalysis>,
    strength: Res<StrengthAnalysis>,
    mut suggestions: ResMut<SuggestionsAnalysis>,
) {
    let Some(current) = current else { return };
    let revision = current.revision();
    if suggestions.busy() || suggestions.result.as_ref().is_some_and(|(r, _)| *r == revision) {
        return;
    }
    let (Some(c), Some(b), Some(s)) =
        (connectedness.current(revision), balance.current(revision), strength.current(revision))
    else {
        return;
    };
    if c.approved && b.approved && s.approved {
        suggestions.result = Some((revision, Vec::new()));
        return;
    }
    let (model, profile, c, b, s) = (current.shared(), profile.0.clone(), c.clone(), b.clone(), s.clone());
    suggestions.start(revision, *threads, move || suggest(&model, &c, &b, &s, &profile));
}

fn finish_suggesting(current: Option<Res<CurrentModel>>, mut suggestions: ResMut<SuggestionsAnalysis>) {
    suggestions.finish(current.map(|c| c.revision()));
}
