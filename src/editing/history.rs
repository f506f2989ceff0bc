//! The history: applies corrections to the current model, undoes and redoes them (asked for by
//! buttons, Ctrl+Z and Ctrl+Y, or a controller's stick pushed left or right), each through the
//! model's one owner, so the analyses run again. The edits are made in the background, in the
//! order asked for: on a large model one is more than a frame's work.

use crate::input::controller::{Controller, ControllerSystems};
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{ChangeModel, ModelOpened, NextModel};
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::Model;
use printready_core::edit::corrections::{Correction, CorrectionError, History};
use std::collections::HashSet;

pub(super) fn plugin(app: &mut App) {
    app.add_message::<Edit>()
        .init_resource::<Corrections>()
        .init_resource::<Editing>()
        .add_systems(Update, undo_with_the_stick.in_set(ControllerSystems::Use))
        .add_systems(Update, undo_with_the_keys.in_set(AppSystems::Input))
        .add_systems(
            Update,
            (start_afresh.run_if(on_message::<ModelOpened>), make_edits).chain().in_set(AppSystems::Change),
        );
}

/// How far left or right a stick must be pushed to undo or redo.
const STICK_PUSH: f32 = 0.7;

/// As in the thesis: the left of a controller's touchpad or thumbstick undoes, the right redoes,
/// once per push.
fn undo_with_the_stick(
    controllers: Query<(Entity, &Controller)>,
    mut pushed: Local<HashSet<Entity>>,
    mut edits: MessageWriter<Edit>,
) {
    for (entity, controller) in &controllers {
        let x = controller.stick.x;
        if x.abs() < STICK_PUSH / 2.0 {
            pushed.remove(&entity);
        } else if x.abs() >= STICK_PUSH && pushed.insert(entity) {
            edits.write(if x < 0.0 { Edit::Undo } else { Edit::Redo });
        }
    }
}

/// Ctrl+Z undoes; Ctrl+Y and Ctrl+Shift+Z redo.
fn undo_with_the_keys(keys: Option<Res<ButtonInput<KeyCode>>>, mut edits: MessageWriter<Edit>) {
    let Some(keys) = keys else { return };
    let control = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    if control && keys.just_pressed(KeyCode::KeyZ) {
        edits.write(if shift { Edit::Redo } else { Edit::Undo });
    } else if control && keys.just_pressed(KeyCode::KeyY) {
        edits.write(Edit::Redo);
    }
}

/// A change to the model asked for by a tool, a button or a key.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum Edit {
    Apply(Correction),
    Undo,
    Redo,
}

/// The corrections made to the current model, and why the last one asked for could not be made.
#[derive(Resource, Clone, Default)]
pub struct Corrections {
    pub history: History,
    pub refused: Option<CorrectionError>,
}

/// The edits asked for and not yet started, and those being made on the async compute pool, on a
/// copy of the model (the analyses may still be reading it) and of the history (its steps are
/// shared, so that copy is cheap); the history shown stays the one before until they are made.
#[derive(Resource, Default)]
pub struct Editing {
    waiting: Vec<Edit>,
    making: Background<Edited>,
}

impl Editing {
    /// Edits are waiting or being made: the app shows that it is busy.
    pub fn busy(&self) -> bool {
        !self.waiting.is_empty() || self.making.busy()
    }
}

/// What a batch of edits made: the model after them (`None` when none changed it) and the
/// corrections with them.
struct Edited {
    model: Option<NextModel>,
    corrections: Corrections,
}

/// A newly opened model has no corrections to undo, nor edits still to make.
fn start_afresh(mut corrections: ResMut<Corrections>, mut editing: ResMut<Editing>) {
    *corrections = Corrections::default();
    *editing = Editing::default();
}

/// Collects the frame's edits; when none are being made, starts the waiting ones as one batch,
/// and hands the model and history a finished batch made over to the model's owner. A batch made
/// for a model since replaced (another opened, an autosave restored) is dropped with its history,
/// as the replacement has its own.
fn make_edits(
    mut edits: MessageReader<Edit>,
    mut editing: ResMut<Editing>,
    mut change: ChangeModel,
    mut corrections: ResMut<Corrections>,
    threads: Res<AnalysisThreads>,
) {
    editing.waiting.extend(edits.read().cloned());
    let revision = change.current().map(|c| c.revision());
    if editing.making.finish(revision)
        && let Some((_, edited)) = editing.making.result.take()
    {
        *corrections = edited.corrections;
        if let Some(model) = edited.model {
            change.change(model);
        }
    }
    let Some(current) = change.current() else { return };
    if editing.making.busy() || editing.waiting.is_empty() {
        return;
    }
    let batch = std::mem::take(&mut editing.waiting);
    let (model, before) = (current.shared(), corrections.clone());
    editing.making.start(current.revision(), *threads, move || edit(&model, before, batch));
}

/// `batch` made on a copy of `model`, in order.
fn edit(model: &Model, mut corrections: Corrections, batch: Vec<Edit>) -> Edited {
    let mut edited = model.clone();
    let Corrections { history, refused } = &mut corrections;
    let mut any = false;
    for edit in batch {
        let done = match edit {
            Edit::Apply(correction) => match history.apply(&mut edited, correction) {
                Ok(()) => true,
                Err(e) => {
                    warn!("a correction refused: {e}");
                    *refused = Some(e);
                    false
                }
            },
            Edit::Undo => history.undo(&mut edited),
            Edit::Redo => history.redo(&mut edited),
        };
        if done {
            *refused = None;
        }
        any |= done;
    }
    Edited { model: any.then(|| NextModel::new(edited)), corrections }
}
