//! A correction being set up in the panel (a pedestal's height, how much of the foot to flatten),
//! shown live: the model is drawn as it would be with it, standing on the plate, until it is added
//! or the slider goes back to nothing.

use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::mesh::{ModelView, build_mesh, model_material};
use crate::model::placement::{InWorkspace, Workspace, on_the_floor};
use crate::schedule::AppSystems;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use printready_core::edit::corrections::{Correction, History};

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Draft>().add_systems(Update, show_draft.in_set(AppSystems::Show));
}

#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct Draft(pub Option<Correction>);

/// The model as the draft would make it.
#[derive(Component)]
#[require(InWorkspace)]
pub struct DraftView;

/// The draft, whether the model changed under it, the model it applies to and the profile that
/// places it.
#[derive(SystemParam)]
struct Drafted<'w, 's> {
    draft: Res<'w, Draft>,
    changed: MessageReader<'w, 's, ModelChanged>,
    current: Option<Res<'w, CurrentModel>>,
    profile: Res<'w, Profile>,
    workspace: Res<'w, Workspace>,
}

fn show_draft(
    mut commands: Commands,
    drafted: Drafted,
    drafts: Query<Entity, With<DraftView>>,
    mut views: Query<&mut Visibility, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Drafted { draft, mut changed, current, profile, workspace } = drafted;
    let model_changed = changed.read().count() > 0;
    if !draft.is_changed() && !model_changed {
        return;
    }
    let Some(current) = current else { return };
    for entity in &drafts {
        commands.entity(entity).despawn();
    }
    let mut drafted = current.model().clone();
    let shown = draft.0.clone().is_some_and(|c| History::default().apply(&mut drafted, c).is_ok());
    for mut visibility in &mut views {
        *visibility = if shown { Visibility::Hidden } else { Visibility::Inherited };
    }
    if shown {
        commands.spawn((
            DraftView,
            Mesh3d(meshes.add(build_mesh(&drafted))),
            MeshMaterial3d(materials.add(model_material())),
            workspace.0 * on_the_floor(&drafted, &profile.0),
        ));
    }
}
