//! The connectedness plugin: on every [`ModelChanged`] the core's analysis runs in the background;
//! at the connectedness step its result colours the model as the thesis did, the main piece green,
//! every other red (the model's own colours at the other steps), and rings each weak joint (where
//! pieces meet only at an edge or a point, or hang on a neck) in yellow.

use crate::analysis::Analysis;
use crate::model::{AppSystems, CurrentModel, ModelChanged, ModelPlacement, Profile};
use crate::stepper::{Step, StepColours};
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::connectedness::{self, AsModelled, Connectedness};

pub type ConnectednessAnalysis = Analysis<Connectedness>;
/// The components as modelled, which need no solid: shown while the whole analysis runs.
pub type ConnectednessFirstLook = Analysis<AsModelled>;

pub fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .init_resource::<ConnectednessFirstLook>()
        .init_resource::<StepColours>()
        .add_systems(
            Update,
            (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            draw_weak_joints
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Connectedness)))
                .in_set(AppSystems::Show),
        );
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
) {
    let model = current.model.clone();
    first_look.start(current.revision, move || connectedness::as_modelled(&model));
    analysis.start_on(&current, &profile.0, connectedness::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
    mut colours: ResMut<StepColours>,
) {
    first_look.finish(current.as_ref().map(|c| c.revision));
    if analysis.finish(current.map(|c| c.revision))
        && let Some((revision, result)) = &analysis.result
    {
        colours.0.insert(Step::Connectedness, (*revision, result.triangle_colours()));
    }
}

fn draw_weak_joints(
    current: Option<Res<CurrentModel>>,
    analysis: Res<ConnectednessAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision) else { return };
    for joint in &result.weak_joints {
        let at = Isometry3d::from_translation(placement.report_point(joint.position_mm));
        gizmos.sphere(at, placement.marker(1.0 / 25.0), Color::srgb(1.0, 0.9, 0.1));
    }
}
