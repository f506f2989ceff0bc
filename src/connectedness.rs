//! The connectedness plugin: on every [`ModelChanged`] the core's analysis runs in the background;
//! at the connectedness step its result colours the model as the thesis did: the main piece green,
//! every other red (the model's own colours at the other steps).

use crate::analysis::Analysis;
use crate::model::{AppSystems, CurrentModel, ModelChanged, Profile};
use crate::stepper::{Step, StepColours};
use bevy::prelude::*;
use printready_core::connectedness::{self, Connectedness};

pub type ConnectednessAnalysis = Analysis<Connectedness>;

pub fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>().init_resource::<StepColours>().add_systems(
        Update,
        (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
    );
}

fn start_analysis(current: Res<CurrentModel>, profile: Res<Profile>, mut analysis: ResMut<ConnectednessAnalysis>) {
    analysis.start_on(&current, &profile.0, connectedness::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut colours: ResMut<StepColours>,
) {
    if analysis.finish(current.map(|c| c.revision))
        && let Some((revision, result)) = &analysis.result
    {
        colours.0.insert(Step::Connectedness, (*revision, result.triangle_colours()));
    }
}
