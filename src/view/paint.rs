//! Paints the shown model in the colours of the step the child is at, or in its own.

use crate::model::current::CurrentModel;
use crate::model::mesh::{ModelView, own_colours};
use crate::schedule::AppSystems;
use crate::steps::step::{Step, StepColours};
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, paint_model.in_set(AppSystems::Show));
}

/// `shown` remembers what the view has, so the mesh is only rewritten when that changes.
fn paint_model(
    current: Option<Res<CurrentModel>>,
    step: Res<Step>,
    colours: Res<StepColours>,
    views: Query<(Entity, &Mesh3d, &ModelView)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut shown: Local<Option<(Entity, Step, u64, bool)>>,
) {
    let Some(current) = current else { return };
    let painted = colours.0.get(&step).filter(|(revision, _)| *revision == current.revision());
    // A view of the revision before (its mesh not yet rebuilt) has other triangles.
    for (view, mesh, _) in views.iter().filter(|(_, _, shows)| shows.revision == current.revision()) {
        let key = Some((view, *step, current.revision(), painted.is_some()));
        if *shown == key {
            continue;
        }
        let per_triangle: Vec<[f32; 4]> = match painted {
            Some((_, colours)) => {
                colours.iter().map(|&[r, g, b]| Color::srgb(r, g, b).to_linear().to_f32_array()).collect()
            }
            None => own_colours(current.model()),
        };
        if let Some(mut mesh) = meshes.get_mut(&mesh.0) {
            let corners: Vec<[f32; 4]> = per_triangle.iter().flat_map(|c| [*c; 3]).collect();
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, corners);
            *shown = key;
        }
    }
}
