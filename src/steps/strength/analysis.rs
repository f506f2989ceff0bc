//! On every [`ModelChanged`] the core's strength analysis runs in the background; at the strength
//! step its result is drawn on the model: each triangle green to red by the safety factor of the
//! cuts through it, each wall too thin to print as an orange dot, and the weakest section as a ring
//! on its cut, red where it would break in a drop, white where it holds.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use crate::steps::step::{Step, StepColours};
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::analysis::strength::{self, Strength};

pub type StrengthAnalysis = Background<Strength>;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<StrengthAnalysis>()
        .add_systems(
            Update,
            (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            draw_strength
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Strength)))
                .in_set(AppSystems::Show),
        );
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<StrengthAnalysis>,
) {
    // The sections alone, as before the finite-element solve: the app does not yet show the
    // solve's result after the sections' (the check and the report do), and the solve's seconds
    // on every edit would keep a child waiting.
    analysis.start_on(&current, &profile.0, *threads, strength::first_look);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    mut analysis: ResMut<StrengthAnalysis>,
    mut colours: ResMut<StepColours>,
) {
    let Some(current) = current else { return };
    if analysis.finish(Some(current.revision()))
        && let Some((revision, result)) = &analysis.result
    {
        // Each triangle's colour by the cuts through it: a large model has many of both.
        let (model, result) = (current.shared(), result.clone());
        let scale = model.print_scale(profile.0.target_size_mm);
        colours.start(Step::Strength, *revision, *threads, move || {
            palette::strength_colours(&result.triangle_safety_factors(&model, scale))
        });
    }
}

fn draw_strength(
    current: Option<Res<CurrentModel>>,
    analysis: Res<StrengthAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    let size = placement.marker(1.0 / 60.0);
    for spot in &result.thin_regions {
        let at = placement.report_point(spot.position_mm);
        gizmos.sphere(Isometry3d::from_translation(at), size, palette::THIN_WALL);
    }
    if let Some(weakest) = result.loads.first() {
        let colour = if weakest.safety_factor < 1.0 { palette::WARNING } else { palette::OUTLINE };
        let normal = Vec3::from_array(std::array::from_fn(|a| if a == weakest.cut.axis { 1.0 } else { 0.0 }));
        let radius = placement.print_length((weakest.area_mm2 / std::f64::consts::PI).sqrt());
        let rotation = Quat::from_rotation_arc(Vec3::Z, normal);
        gizmos.circle(Isometry3d::new(placement.print_point(weakest.centroid_mm), rotation), radius.max(size), colour);
    }
}
