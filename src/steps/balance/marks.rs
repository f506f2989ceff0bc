//! At the balance step the analysis is drawn on the model: the floor hull in white, the
//! as-printed centre of mass as a red dot with a line down to the build plate, the edge it would
//! tip over in orange.

use super::analysis::BalanceAnalysis;
use super::simulation::Fall;
use crate::model::current::CurrentModel;
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use crate::steps::step::Step;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Startup, draw_on_top.run_if(resource_exists::<GizmoConfigStore>)).add_systems(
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

fn draw_balance(
    current: Option<Res<CurrentModel>>,
    analysis: Res<BalanceAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    fall: Option<Res<Fall>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    let world = |p: [f64; 3]| placement.report_point(p);
    let hull: Vec<Vec3> = result.floor_hull_mm.iter().map(|p| world(*p)).collect();
    if let Some(first) = hull.first() {
        gizmos.linestrip(hull.iter().copied().chain(std::iter::once(*first)), palette::OUTLINE);
    }
    let radius = placement.marker(1.0 / 60.0);
    // While the model is let go it moves away from where it was weighed: its floor stays drawn.
    if fall.is_none() {
        let com = world(result.com_print_mm);
        let floor = hull.first().map_or(com.y, |p| p.y);
        gizmos.sphere(Isometry3d::from_translation(com), radius, palette::WARNING);
        gizmos.line(com, Vec3::new(com.x, floor, com.z), palette::WARNING);
    }
    // The edge it would tip over, raised a hair so the plate does not hide it.
    let [a, b] = result.tip_edge_mm.map(|p| world(p) + Vec3::Y * 0.0005);
    gizmos.line(a, b, palette::TIP_EDGE);
    for end in [a, b] {
        gizmos.sphere(Isometry3d::from_translation(end), radius * 0.6, palette::TIP_EDGE);
    }
}
