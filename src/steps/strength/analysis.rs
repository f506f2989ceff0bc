//! On every [`ModelChanged`] the core's strength analysis runs in the background in two passes:
//! the first look by the sections (a fraction of a second), then the finite-element solve, which
//! judges it (seconds) and gives the verdict. At the strength step the latest is drawn on the
//! model: each triangle green to red by the safety factor near it (the cuts' at first, the
//! solve's once it judges), each wall too thin to print as an orange dot, each place held up from
//! both sides too thin for the solve to check as an orange ring on its cut, and what decides the
//! verdict, red where it would break in a drop, white where it holds: the weakest section as a
//! ring on its cut, or the solve's weakest place, or where it buckles, as a ball.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use crate::steps::step::{Step, StepColours, analysed_at};
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::analysis::strength::{self, Deciding, FILE_AXES, Strength};

/// The verdict: the first look judged by the finite-element solve.
pub type StrengthAnalysis = Background<Strength>;

/// The sections' first look, shown while the solve runs.
#[derive(Resource, Default, Deref, DerefMut)]
pub struct StrengthFirstLook(Background<Strength>);

impl StrengthFirstLook {
    /// The latest strength result for `revision`: the verdict once it is in, else the first look.
    pub fn latest<'a>(&'a self, verdict: &'a StrengthAnalysis, revision: u64) -> Option<&'a Strength> {
        verdict.current(revision).or_else(|| self.current(revision))
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<StrengthFirstLook>()
        .init_resource::<StrengthAnalysis>()
        .add_systems(
            Update,
            (
                start_first_look.run_if(on_message::<ModelChanged>.and_then(analysed_at(Step::Strength))),
                finish_first_look,
                finish_solve,
            )
                .chain()
                .in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            draw_strength
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Strength)))
                .in_set(AppSystems::Show),
        );
}

fn start_first_look(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    threads: Res<AnalysisThreads>,
    (mut first_look, mut verdict): (ResMut<StrengthFirstLook>, ResMut<StrengthAnalysis>),
) {
    // A solve of the revision before is stale.
    verdict.stop();
    first_look.start_on(&current, &profile.0, *threads, strength::first_look);
}

/// The first look in: its colours, and the solve that judges it.
fn finish_first_look(
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    (mut first_look, mut verdict): (ResMut<StrengthFirstLook>, ResMut<StrengthAnalysis>),
    mut colours: ResMut<StepColours>,
) {
    let Some(current) = current else { return };
    if !first_look.finish(Some(current.revision())) {
        return;
    }
    let Some((revision, result)) = &first_look.result else { return };
    colour(&current, &profile, *threads, *revision, result, &mut colours);
    let (model, profile, solid, first) = (current.shared(), profile.0.clone(), current.solid().clone(), result.clone());
    verdict.start(*revision, *threads, move || {
        let elasticity = strength::finite_elements(solid.get(&model, &profile), &profile, &first.held);
        first.judged_by(elasticity, &model, &profile)
    });
}

/// The verdict in: the solve's colours where it judges.
fn finish_solve(
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    mut verdict: ResMut<StrengthAnalysis>,
    mut colours: ResMut<StepColours>,
) {
    let Some(current) = current else { return };
    if verdict.finish(Some(current.revision()))
        && let Some((revision, result)) = &verdict.result
        && result.elements.is_some()
    {
        colour(&current, &profile, *threads, *revision, result, &mut colours);
    }
}

/// Colours each triangle by the safety factor near it, in the background: a large model has many
/// triangles, and many cuts and elements near each.
fn colour(
    current: &CurrentModel,
    profile: &Profile,
    threads: AnalysisThreads,
    revision: u64,
    result: &Strength,
    colours: &mut StepColours,
) {
    let (model, result) = (current.shared(), result.clone());
    let scale = model.print_scale(profile.0.target_size_mm);
    colours.start(Step::Strength, revision, threads, move || {
        palette::strength_colours(&result.triangle_safety_factors(&model, scale))
    });
}

/// The radius of a round region of the area, mm: a cut's ring.
fn round_radius_mm(area_mm2: f64) -> f64 {
    (area_mm2 / std::f64::consts::PI).sqrt()
}

fn draw_strength(
    current: Option<Res<CurrentModel>>,
    (first_look, verdict): (Res<StrengthFirstLook>, Res<StrengthAnalysis>),
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = first_look.latest(&verdict, current.revision()) else { return };
    let size = placement.marker(1.0 / 60.0);
    for spot in &result.thin_regions {
        let at = placement.report_point(spot.position_mm);
        gizmos.sphere(Isometry3d::from_translation(at), size, palette::THIN_WALL);
    }
    // The places held up from both sides too thin for the solve's elements: an orange ring on
    // each one's cut.
    for held in result.held_both_ways.iter().flat_map(|h| &h.too_thin_for_the_elements) {
        let at = placement.report_point(held.position_mm);
        let mut along = held.position_mm;
        along[FILE_AXES.iter().position(|&a| a == held.axis).unwrap_or(1)] += 1.0;
        let normal = (placement.report_point(along) - at).normalize_or(Vec3::Y);
        let radius = placement.print_length(round_radius_mm(held.area_mm2)).max(size);
        gizmos.circle(Isometry3d::new(at, Quat::from_rotation_arc(Vec3::Z, normal)), radius, palette::THIN_WALL);
    }
    match &result.deciding {
        // The solve's weakest place, or where it buckles: a ball.
        Some(deciding @ (Deciding::FiniteElements(_) | Deciding::Buckling(_))) => {
            let colour = if deciding.safety_factor() < 1.0 { palette::WARNING } else { palette::OUTLINE };
            let at = placement.report_point(deciding.position_mm());
            gizmos.sphere(Isometry3d::from_translation(at), 2.0 * size, colour);
        }
        // The weakest section: a ring on its cut.
        _ => {
            if let Some(weakest) = result.loads.first() {
                let colour = if weakest.safety_factor < 1.0 { palette::WARNING } else { palette::OUTLINE };
                let normal = Vec3::from_array(std::array::from_fn(|a| if a == weakest.cut.axis { 1.0 } else { 0.0 }));
                let radius = placement.print_length(round_radius_mm(weakest.area_mm2));
                let rotation = Quat::from_rotation_arc(Vec3::Z, normal);
                let centre = Isometry3d::new(placement.print_point(weakest.centroid_mm), rotation);
                gizmos.circle(centre, radius.max(size), colour);
            }
        }
    }
}
