//! Whether anything is still being worked out in the background: the screenshot, the timedemo
//! and the tests wait until what is shown is final.

use super::paint::Painting;
use crate::editing::autosave::Finding;
use crate::editing::history::Editing;
use crate::model::load::Loading;
use crate::model::mesh::MeshBuilding;
use crate::model::placement::SurfaceIndex;
use crate::steps::balance::analysis::BalanceAnalysis;
use crate::steps::balance::simulation::Dropping;
use crate::steps::connectedness::ConnectednessAnalysis;
use crate::steps::step::StepColours;
use crate::steps::strength::analysis::{StrengthAnalysis, StrengthFirstLook};
use crate::steps::strength::cross_section::Slicing;
use crate::steps::suggestions::SuggestionsAnalysis;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;

/// Whether a model is still being opened, drawn, indexed or painted, an autosave looked for, an
/// edit made, a model made ready to drop, or any analysis or cut of it still running.
#[derive(SystemParam)]
pub struct BackgroundWork<'w> {
    loading: Res<'w, Loading>,
    finding: Res<'w, Finding>,
    editing: Res<'w, Editing>,
    surface: Res<'w, SurfaceIndex>,
    mesh: Res<'w, MeshBuilding>,
    painting: Res<'w, Painting>,
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    dropping: Res<'w, Dropping>,
    strength_first: Res<'w, StrengthFirstLook>,
    strength: Res<'w, StrengthAnalysis>,
    colours: Res<'w, StepColours>,
    suggestions: Res<'w, SuggestionsAnalysis>,
    slicing: Res<'w, Slicing>,
}

impl BackgroundWork<'_> {
    pub fn any(&self) -> bool {
        self.loading.busy()
            || self.finding.busy()
            || self.editing.busy()
            || self.surface.busy()
            || self.mesh.busy()
            || self.painting.busy()
            || self.connectedness.busy()
            || self.balance.busy()
            || self.dropping.busy()
            || self.strength_first.busy()
            || self.strength.busy()
            || self.colours.busy()
            || self.suggestions.busy()
            || self.slicing.busy()
    }
}
