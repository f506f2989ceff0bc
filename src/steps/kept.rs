//! The verdicts of a model as it was opened, kept beside its file (in `.printready/checks/`) for
//! the Models window's marks; the class report keeps its own the same way. Those of an edited
//! model are not the file's, and are not kept; nor are any in the open day's demo, which writes
//! nothing beside the models it shows.

use super::gate::Verdicts;
use super::step::Step;
use crate::model::current::{CurrentModel, ModelOpened};
use crate::schedule::AppSystems;
use bevy::prelude::*;
use bevy::tasks::IoTaskPool;
use printready_core::io::library::{self, remember_verdicts};
use std::path::PathBuf;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Unkept>()
        .insert_resource(KeepBesideModels(true))
        .add_systems(Update, keep_verdicts.run_if(|keep: Res<KeepBesideModels>| keep.0).in_set(AppSystems::Show));
}

/// Whether what printready learns of a model (its verdicts here, its picture in
/// `view::thumbnails`) is kept beside its file.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeepBesideModels(pub bool);

/// The file opened last, and its revision once it is the current model, until its verdicts are
/// kept.
#[derive(Resource, Default, Debug)]
pub struct Unkept(Option<(PathBuf, Option<u64>)>);

fn keep_verdicts(
    mut opened: MessageReader<ModelOpened>,
    current: Option<Res<CurrentModel>>,
    verdicts: Verdicts,
    mut unkept: ResMut<Unkept>,
) {
    if let Some(last) = opened.read().last() {
        unkept.0 = Some((last.path.clone(), None));
    }
    let (Some((path, revision)), Some(current)) = (&mut unkept.0, current) else { return };
    if current.path() != path.as_path() {
        return;
    }
    let opened_revision = *revision.get_or_insert(current.revision());
    if current.revision() != opened_revision {
        // Edited before its checks were done.
        unkept.0 = None;
        return;
    }
    let [Some(one_piece), Some(stands), Some(strong)] = Step::CHECKS.map(|step| verdicts.of(step)) else { return };
    let file = path.clone();
    unkept.0 = None;
    IoTaskPool::get()
        .spawn(async move {
            if let Err(e) = remember_verdicts(&file, library::Verdicts { one_piece, stands, strong }) {
                warn!("{}: its verdicts are not kept: {e}", file.display());
            }
        })
        .detach();
}
