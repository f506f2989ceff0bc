//! The connectedness plugin: on every [`ModelChanged`] the core's analysis runs in the background;
//! at the connectedness step its result colours the model as the thesis did: the main piece green,
//! every other red (the model's own colours at the other steps).

use crate::analysis::Analysis;
use crate::model::{AppSystems, CurrentModel, ModelChanged, ModelView, Profile, own_colours};
use crate::stepper::Step;
use bevy::prelude::*;
use printready_core::connectedness::{self, Connectedness};

pub type ConnectednessAnalysis = Analysis<Connectedness>;

pub fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .add_systems(
            Update,
            (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
        )
        .add_systems(Update, colour_pieces.in_set(AppSystems::Show));
}

fn start_analysis(current: Res<CurrentModel>, profile: Res<Profile>, mut analysis: ResMut<ConnectednessAnalysis>) {
    analysis.start_on(&current, &profile.0, connectedness::analyse);
}

fn finish_analysis(current: Option<Res<CurrentModel>>, mut analysis: ResMut<ConnectednessAnalysis>) {
    analysis.finish(current.map(|c| c.revision));
}

/// Colours the shown model by piece at the connectedness step, in its own colours otherwise;
/// `shown` remembers which view has which, so the mesh is only rewritten when that changes.
fn colour_pieces(
    current: Option<Res<CurrentModel>>,
    step: Option<Res<Step>>,
    analysis: Res<ConnectednessAnalysis>,
    views: Query<(Entity, &Mesh3d), With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut shown: Local<Option<(Entity, bool)>>,
) {
    let Some(current) = current else { return };
    let by_piece = step.is_none_or(|s| *s == Step::Connectedness);
    let result = analysis.current(current.revision).filter(|_| by_piece);
    for (view, mesh) in &views {
        if *shown == Some((view, result.is_some())) {
            continue;
        }
        let colours: Vec<[f32; 4]> = match result {
            Some(result) => result
                .triangle_colours()
                .iter()
                .map(|&[r, g, b]| Color::srgb(r, g, b).to_linear().to_f32_array())
                .collect(),
            None => own_colours(&current.model),
        };
        if let Some(mut mesh) = meshes.get_mut(&mesh.0) {
            let corners: Vec<[f32; 4]> = colours.iter().flat_map(|c| [*c; 3]).collect();
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, corners);
            *shown = Some((view, result.is_some()));
        }
    }
}
