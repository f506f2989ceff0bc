//! A correction being set up in the panel (a pedestal's height, how much of the foot to flatten),
//! shown live: the model is drawn as it would be with it, standing on the plate, until it is added
//! or the slider goes back to nothing. The preview is made in the background; while the slider
//! moves, the one shown is the last made, and the latest position is made next.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::model::mesh::{ModelView, build_mesh, model_material};
use crate::model::placement::{InWorkspace, Workspace, on_the_floor};
use crate::schedule::AppSystems;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use printready_core::edit::corrections::{Correction, History};
use printready_core::{Model, PrintProfile};

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Draft>().init_resource::<Drafting>().add_systems(Update, show_draft.in_set(AppSystems::Show));
}

#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct Draft(pub Option<Correction>);

/// The model as the draft would make it.
#[derive(Component)]
#[require(InWorkspace)]
pub struct DraftView;

/// The preview being made: the model with the draft applied, its mesh and where it stands, on the
/// async compute pool (it grows with the model). One at a time; the latest draft is made next, and
/// a preview of a revision no longer current is dropped. `None` when the draft cannot be applied.
pub type Drafting = Background<Option<(Mesh, Transform)>>;

/// What the preview needs: the draft, the model it applies to, where it would stand.
#[derive(SystemParam)]
struct Drafted<'w> {
    draft: Res<'w, Draft>,
    current: Option<Res<'w, CurrentModel>>,
    profile: Res<'w, Profile>,
    workspace: Res<'w, Workspace>,
    threads: Res<'w, AnalysisThreads>,
}

fn preview(
    model: &Model,
    correction: Correction,
    profile: &PrintProfile,
    workspace: Workspace,
) -> Option<(Mesh, Transform)> {
    let mut drafted = model.clone();
    History::default().apply(&mut drafted, correction).ok()?;
    Some((build_mesh(&drafted), workspace.0 * on_the_floor(&drafted, drafted.bounds(), profile)))
}

fn show_draft(
    mut commands: Commands,
    drafted: Drafted,
    (mut drafting, mut asked): (ResMut<Drafting>, Local<Option<(u64, Correction)>>),
    drafts: Query<Entity, With<DraftView>>,
    mut views: Query<&mut Visibility, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Drafted { draft, current, profile, workspace, threads } = drafted;
    let Some(current) = current else { return };
    let revision = current.revision();
    let wanted = draft.0.clone().map(|c| (revision, c));
    let mut shown = !drafts.is_empty();
    if wanted.is_none() || drafting.finish(Some(revision)) {
        for entity in &drafts {
            commands.entity(entity).despawn();
        }
        shown = false;
        // The latest preview made, unless the draft has gone back to nothing since.
        if let (Some(_), Some((_, Some((mesh, at))))) = (&wanted, drafting.result.take()) {
            commands.spawn((DraftView, Mesh3d(meshes.add(mesh)), MeshMaterial3d(materials.add(model_material())), at));
            shown = true;
        }
    }
    if wanted != *asked && !drafting.busy() {
        *asked = wanted.clone();
        if let Some((_, correction)) = wanted {
            let (model, profile, workspace) = (current.shared(), profile.0.clone(), *workspace);
            drafting.start(revision, *threads, move || preview(&model, correction, &profile, workspace));
        }
    }
    // The preview stands in the model's place, whichever mesh of it is shown.
    let visibility = if shown { Visibility::Hidden } else { Visibility::Inherited };
    for mut view in &mut views {
        view.set_if_neq(visibility);
    }
}
