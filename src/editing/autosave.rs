//! The autosave: after every correction, undo or redo, the corrected model and its history
//! are written to `.printready/NAME.autosave.json` beside the original (never over it; the
//! Models window and the class report leave that folder out), atomically and in the background, with
//! the source file it was made from. Opening that same file again offers to restore it, so a crash
//! or a killed process loses no correction; a file changed since (a newer save from Blocks) opens as
//! it is, and the autosave is set aside beside it, never offered over the newer model.

use super::history::Corrections;
use crate::model::current::{ChangeModel, CurrentModel, ModelChanged, ModelOpened, NextModel};
use crate::model::source::SourceFile;
use crate::schedule::AppSystems;
use bevy::prelude::*;
use bevy::tasks::{IoTaskPool, Task, futures::check_ready};
use printready_core::Model;
use printready_core::edit::corrections::History;
use printready_core::io::export::write_atomically;
use serde::{Deserialize, Serialize};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

pub(super) fn plugin(app: &mut App) {
    app.add_message::<Restore>()
        .init_resource::<Saving>()
        .init_resource::<Finding>()
        .init_resource::<OpenedSource>()
        .add_systems(
            Update,
            (find_autosave.run_if(on_message::<ModelOpened>), offer_what_was_found, answer_offer)
                .chain()
                .in_set(AppSystems::Change),
        )
        .add_systems(Update, save_changes.in_set(AppSystems::Show));
}

/// Where the autosave of the model at `path` goes.
pub fn autosave_path(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(".printready").join(format!("{name}.autosave.json"))
}

/// Where an autosave made from another version of the model's file is set aside.
pub fn set_aside_path(autosave: &Path, saved_unix_s: u64) -> PathBuf {
    let mut aside = autosave.with_extension("").into_os_string();
    aside.push(format!("-{saved_unix_s}.json"));
    aside.into()
}

/// What is saved: the corrected model, the corrections to undo and redo, when, and the file the
/// model was read from (none in an autosave of an earlier printready).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Autosave {
    pub model: Model,
    pub history: History,
    pub saved_unix_s: u64,
    #[serde(default)]
    pub source: Option<SourceFile>,
}

/// The open model's file as it was read (none before one is): what its autosaves are made from.
#[derive(Resource, Default)]
struct OpenedSource(Option<SourceFile>);

/// An autosave made from another version of the file just opened, moved to `file`: the child is
/// told the model changed in Blocks, and where the old corrections are.
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct SetAside {
    pub file: PathBuf,
}

/// An autosave found when its model was opened, offered to the child.
#[derive(Resource, Clone, Debug)]
pub struct RestoreOffer {
    pub file: PathBuf,
    pub saved: Autosave,
}

impl RestoreOffer {
    /// Minutes since it was saved.
    pub fn minutes_ago(&self) -> u64 {
        let now = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
        now.saturating_sub(self.saved.saved_unix_s) / 60
    }
}

/// The answer to a [`RestoreOffer`].
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Restore {
    /// Go on from the saved corrections.
    Accept,
    /// Start afresh from the file, and forget the autosave.
    Decline,
}

/// The save being written, and whether a change came while it was.
#[derive(Resource, Default)]
struct Saving {
    running: Option<Task<Result<(), String>>>,
    /// A change is waiting to be saved.
    pending: bool,
}

/// The autosave of the file just opened being read, on the IO pool: a large model's is megabytes
/// of JSON, more than a frame's work to parse. Another file opened drops it.
#[derive(Resource, Default)]
pub struct Finding(Option<Task<Found>>);

impl Finding {
    pub fn busy(&self) -> bool {
        self.0.is_some()
    }
}

/// What was found beside the file just opened.
enum Found {
    Nothing,
    Offer(Box<RestoreOffer>),
    SetAside(SetAside),
}

/// Starts looking for an autosave of the file just opened.
fn find_autosave(
    mut commands: Commands,
    mut opened: MessageReader<ModelOpened>,
    mut opened_source: ResMut<OpenedSource>,
    mut finding: ResMut<Finding>,
) {
    let Some(ModelOpened { path, source, .. }) = opened.read().last() else { return };
    commands.remove_resource::<RestoreOffer>();
    commands.remove_resource::<SetAside>();
    opened_source.0 = Some(source.clone());
    let (file, source) = (autosave_path(path), source.clone());
    finding.0 = Some(IoTaskPool::get().spawn(async move { look_beside(file, &source) }));
}

/// Offers the autosave at `file` if it was made from this very file (`source`); sets it aside if
/// it was made from another version (or one it cannot tell).
fn look_beside(file: PathBuf, source: &SourceFile) -> Found {
    let Ok(text) = std::fs::read_to_string(&file) else { return Found::Nothing };
    let saved = match serde_json::from_str::<Autosave>(&text) {
        Ok(saved) => saved,
        Err(e) => {
            warn!("{}: not an autosave printready can read ({e}); left as it is", file.display());
            return Found::Nothing;
        }
    };
    if saved.source.as_ref().is_some_and(|then| then.same_contents(source)) {
        return Found::Offer(Box::new(RestoreOffer { file, saved }));
    }
    let aside = set_aside_path(&file, saved.saved_unix_s);
    match std::fs::rename(&file, &aside) {
        Ok(()) => Found::SetAside(SetAside { file: aside }),
        Err(e) => {
            warn!("{}: made from another version of the model, and cannot be set aside: {e}", file.display());
            Found::Nothing
        }
    }
}

fn offer_what_was_found(mut commands: Commands, mut finding: ResMut<Finding>) {
    let Some(found) = finding.0.as_mut().and_then(check_ready) else { return };
    finding.0 = None;
    match found {
        Found::Nothing => {}
        Found::Offer(offer) => commands.insert_resource(*offer),
        Found::SetAside(aside) => commands.insert_resource(aside),
    }
}

fn answer_offer(
    mut commands: Commands,
    mut answers: MessageReader<Restore>,
    offer: Option<ResMut<RestoreOffer>>,
    mut change: ChangeModel,
    mut corrections: ResMut<Corrections>,
) {
    let (Some(answer), Some(mut offer)) = (answers.read().last(), offer) else { return };
    if change.current().is_none() {
        return;
    }
    commands.remove_resource::<RestoreOffer>();
    match answer {
        Restore::Accept => {
            // The offer is removed: its model and history are taken, not copied.
            let saved = std::mem::take(&mut offer.saved);
            change.change(NextModel::new(saved.model));
            *corrections = Corrections { history: saved.history, refused: None };
        }
        Restore::Decline => {
            if let Err(e) = std::fs::remove_file(&offer.file) {
                warn!("{}: cannot be removed: {e}", offer.file.display());
            }
        }
    }
}

/// After each change with corrections to keep, the model and its history are written in the
/// background; one save at a time, the latest change last.
fn save_changes(
    mut changes: MessageReader<ModelChanged>,
    mut saving: ResMut<Saving>,
    (current, opened_source): (Option<Res<CurrentModel>>, Res<OpenedSource>),
    corrections: Res<Corrections>,
) {
    if changes.read().last().is_some() && (corrections.history.can_undo() || corrections.history.can_redo()) {
        saving.pending = true;
    }
    if let Some(task) = saving.running.as_mut() {
        match check_ready(task) {
            None => return,
            Some(Err(e)) => error!("the autosave failed: {e}"),
            Some(Ok(())) => {}
        }
        saving.running = None;
    }
    let Some(current) = current.filter(|_| saving.pending) else { return };
    saving.pending = false;
    let file = autosave_path(current.path());
    let saved_unix_s = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (model, history, source) = (current.shared(), corrections.history.clone(), opened_source.0.clone());
    saving.running = Some(IoTaskPool::get().spawn(async move {
        // The copy the file is written from, made here rather than in the frame.
        save(&file, &Autosave { model: (*model).clone(), history, saved_unix_s, source })
    }));
}

fn save(file: &Path, autosave: &Autosave) -> Result<(), String> {
    let folder = file.parent().ok_or("no folder for the autosave")?;
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let json = serde_json::to_vec(autosave).map_err(|e| e.to_string())?;
    write_atomically(file, |w| w.write_all(&json)).map_err(|e| e.to_string())
}
