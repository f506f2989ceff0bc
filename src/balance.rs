//! The balance plugin: on every [`ModelChanged`] the core's balance analysis runs in the
//! background; at the balance step its result is drawn on the model: the floor hull in white, the
//! as-printed centre of mass as a red dot with a line down to the build plate, the edge it would
//! tip over in orange.

use crate::analysis::Analysis;
use crate::balance_sim::Fall;
use crate::model::{AppSystems, CurrentModel, ModelChanged, ModelPlacement, Profile};
use crate::stepper::Step;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::balance::{self, Balance, FirstLook};

pub type BalanceAnalysis = Analysis<Balance>;
/// The thesis's estimate, which needs no solid: shown while the whole analysis runs.
pub type BalanceFirstLook = Analysis<FirstLook>;

pub fn plugin(app: &mut App) {
    app.init_resource::<BalanceAnalysis>()
        .init_resource::<BalanceFirstLook>()
        .add_systems(Startup, draw_on_top.run_if(resource_exists::<GizmoConfigStore>))
        .add_systems(
            Update,
            (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            draw_balance
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Balance)))
                .in_set(AppSystems::Show),
        );
}

/// The centre of mass lies inside the model: its dot and line are drawn over it, not hidden.
fn draw_on_top(mut store: ResMut<GizmoConfigStore>) {
    store.config_mut::<DefaultGizmoConfigGroup>().0.depth_bias = -1.0;
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    mut analysis: ResMut<BalanceAnalysis>,
    mut first_look: ResMut<BalanceFirstLook>,
) {
    let (model, profile_now) = (current.model.clone(), profile.0.clone());
    first_look.start(current.revision, move || balance::first_look(&model, &profile_now));
    analysis.start_on(&current, &profile.0, balance::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<BalanceAnalysis>,
    mut first_look: ResMut<BalanceFirstLook>,
) {
    let revision = current.map(|c| c.revision);
    first_look.finish(revision);
    analysis.finish(revision);
}

fn draw_balance(
    current: Option<Res<CurrentModel>>,
    analysis: Res<BalanceAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    fall: Option<Res<Fall>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision) else { return };
    let world = |p: [f64; 3]| placement.report_point(p);
    let hull: Vec<Vec3> = result.floor_hull_mm.iter().map(|p| world(*p)).collect();
    if let Some(first) = hull.first() {
        gizmos.linestrip(hull.iter().copied().chain(std::iter::once(*first)), Color::WHITE);
    }
    let radius = placement.marker(1.0 / 60.0);
    // While the model is let go it moves away from where it was weighed: its floor stays drawn.
    if fall.is_none() {
        let com = world(result.com_print_mm);
        let floor = hull.first().map_or(com.y, |p| p.y);
        gizmos.sphere(Isometry3d::from_translation(com), radius, Color::srgb(0.9, 0.1, 0.1));
        gizmos.line(com, Vec3::new(com.x, floor, com.z), Color::srgb(0.9, 0.1, 0.1));
    }
    // The edge it would tip over, raised a hair so the plate does not hide it.
    let orange = Color::srgb(1.0, 0.55, 0.1);
    let [a, b] = result.tip_edge_mm.map(|p| world(p) + Vec3::Y * 0.0005);
    gizmos.line(a, b, orange);
    for end in [a, b] {
        gizmos.sphere(Isometry3d::from_translation(end), radius * 0.6, orange);
    }
}
