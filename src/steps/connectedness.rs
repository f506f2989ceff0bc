//! The connectedness step: on every [`ModelChanged`] the core's analysis runs in the background;
//! its result colours the model as the thesis did, the main piece green, every other red, and at
//! this step each weak joint (where pieces meet only at an edge or a point, or hang on a neck) is
//! ringed in yellow.

use super::step::{Step, StepColours};
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::analysis::connectedness::{self, AsModelled, Connectedness};

pub type ConnectednessAnalysis = Background<Connectedness>;
/// The components as modelled, which need no solid: shown while the whole analysis runs.
pub type ConnectednessFirstLook = Background<AsModelled>;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .init_resource::<ConnectednessFirstLook>()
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
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
) {
    let model = current.model().clone();
    first_look.start(current.revision(), *threads, move || connectedness::as_modelled(&model));
    analysis.start_on(&current, &profile.0, *threads, connectedness::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
    mut colours: ResMut<StepColours>,
) {
    let revision = current.map(|c| c.revision());
    first_look.finish(revision);
    if analysis.finish(revision)
        && let Some((revision, result)) = &analysis.result
    {
        colours.0.insert(Step::Connectedness, (*revision, palette::piece_colours(result)));
    }
}

fn draw_weak_joints(
    current: Option<Res<CurrentModel>>,
    analysis: Res<ConnectednessAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    for joint in &result.weak_joints {
        let at = Isometry3d::from_translation(placement.report_point(joint.position_mm));
        gizmos.sphere(at, placement.marker(1.0 / 25.0), palette::WEAK_JOINT);
    }
}
