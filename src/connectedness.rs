//! The connectedness plugin: on every [`ModelChanged`] the core's analysis runs on the async
//! compute pool; a result for a model that is no longer current is dropped. The result colours the
//! model as the thesis did: the main piece green, every other red.

use crate::model::{CurrentModel, ModelChanged, ModelView, Profile};
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use printready_core::connectedness::{self, Connectedness};
use printready_core::solid::Solid;

pub fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .add_systems(Update, (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain());
}

/// The analysis in progress, if any, and the latest result with the revision it is for.
#[derive(Resource, Default)]
pub struct ConnectednessAnalysis {
    running: Option<(u64, Task<Connectedness>)>,
    pub result: Option<(u64, Connectedness)>,
}

impl ConnectednessAnalysis {
    /// An analysis is running: the app shows that it is busy.
    pub fn busy(&self) -> bool {
        self.running.is_some()
    }
}

fn start_analysis(current: Res<CurrentModel>, profile: Res<Profile>, mut analysis: ResMut<ConnectednessAnalysis>) {
    let (model, profile) = (current.model.clone(), profile.0.clone());
    let task = AsyncComputeTaskPool::get().spawn(async move {
        let solid = Solid::build(&model, &profile);
        connectedness::analyse(&model, &solid, &profile)
    });
    // Replacing a running task drops it, which cancels it: its model is already stale.
    analysis.running = Some((current.revision, task));
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    views: Query<&Mesh3d, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    let Some((revision, task)) = analysis.running.as_mut() else { return };
    let Some(result) = check_ready(task) else { return };
    let revision = *revision;
    analysis.running = None;
    if current.is_none_or(|c| c.revision != revision) {
        return;
    }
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
    analysis.result = Some((revision, result));
}
