//! Paints the shown model in the colours of the step the child is at, or in its own. The corners'
//! colours are worked out in the background (three a triangle: for a million triangles, more than
//! a frame's work); the mesh keeps the colours it has until they are ready.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::CurrentModel;
use crate::model::mesh::{ModelView, own_colours};
use crate::palette::Srgb;
use crate::schedule::AppSystems;
use crate::steps::step::{Step, StepColours};
use bevy::prelude::*;
use std::sync::Arc;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Painting>().add_systems(Update, paint_model.in_set(AppSystems::Show));
}

/// The colours a view is painted in: a step's, or (`None`) the model's own, which a view's mesh is
/// built with.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Painted(pub Option<Step>);

/// The view being painted, in what, and its corners' colours once worked out.
pub type Painting = Background<(Entity, Painted, Vec<[f32; 4]>)>;

/// Starts painting the current revision's view when the step or its colours change, and puts
/// the finished colours on its mesh.
fn paint_model(
    mut commands: Commands,
    current: Option<Res<CurrentModel>>,
    (step, colours): (Res<Step>, Res<StepColours>),
    views: Query<(Entity, &Mesh3d, &ModelView, Option<&Painted>)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut painting: ResMut<Painting>,
    mut asked: Local<Option<(Entity, Painted)>>,
) {
    let Some(current) = current else { return };
    let revision = current.revision();
    // A view of the revision before (its mesh not yet rebuilt) has other triangles.
    let Some((view, _, _, painted)) = views.iter().find(|(_, _, shows, _)| shows.revision == revision) else {
        return;
    };
    let step_colours = colours.current(*step, revision);
    let wanted = Painted(step_colours.map(|_| *step));
    if *asked != Some((view, wanted)) {
        *asked = Some((view, wanted));
        // What is being painted is no longer wanted, whether or not the view has what is.
        painting.stop();
        if painted.copied().unwrap_or_default() != wanted {
            let (per_triangle, model) = (step_colours.cloned(), current.shared());
            painting.start(revision, AnalysisThreads(1), move || {
                let corners = match per_triangle {
                    Some(colours) => corner_colours(&colours),
                    None => own_colours(&model).into_iter().flat_map(|c| [c; 3]).collect(),
                };
                (view, wanted, corners)
            });
        }
    }
    if painting.finish(Some(revision))
        && let Some((_, (view, painted, corners))) = painting.result.take()
        && let Ok((_, mesh, _, _)) = views.get(view)
        && let Some(mut mesh) = meshes.get_mut(&mesh.0)
    {
        mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, corners);
        commands.entity(view).insert(painted);
    }
}

/// A step's triangle colours (sRGB) as the mesh's corners take them (linear, three a triangle).
fn corner_colours(per_triangle: &Arc<Vec<Srgb>>) -> Vec<[f32; 4]> {
    per_triangle.iter().flat_map(|&[r, g, b]| [Color::srgb(r, g, b).to_linear().to_f32_array(); 3]).collect()
}
