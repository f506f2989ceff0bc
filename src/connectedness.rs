//! The connectedness plugin: on every [`ModelChanged`] the core's analysis runs in the background;
//! its result colours the model as the thesis did: the main piece green, every other red.

use crate::analysis::Analysis;
use crate::model::{CurrentModel, ModelChanged, ModelView, Profile};
use bevy::prelude::*;
use printready_core::connectedness::{self, Connectedness};

pub type ConnectednessAnalysis = Analysis<Connectedness>;

pub fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .add_systems(Update, (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain());
}

fn start_analysis(current: Res<CurrentModel>, profile: Res<Profile>, mut analysis: ResMut<ConnectednessAnalysis>) {
    analysis.start_on(&current, &profile.0, connectedness::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    views: Query<&Mesh3d, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    if !analysis.finish(current.map(|c| c.revision)) {
        return;
    }
    let Some((_, result)) = &analysis.result else { return };
    let colours: Vec<[f32; 4]> = result
        .triangle_colours()
        .iter()
        .flat_map(|&[r, g, b]| [Color::srgb(r, g, b).to_linear().to_f32_array(); 3])
        .collect();
    for view in &views {
        if let Some(mut mesh) = meshes.get_mut(&view.0) {
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, colours.clone());
        }
    }
}
