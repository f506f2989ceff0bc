//! The history: applies corrections to the current model, undoes and redoes them (asked for by
//! buttons, Ctrl+Z and Ctrl+Y, or a controller's stick pushed left or right), each through the
//! model's one owner, so the analyses run again.

use crate::input::controller::{Controller, ControllerSystems};
use crate::model::current::{ChangeModel, ModelOpened};
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::edit::corrections::{Correction, CorrectionError, History};
use std::collections::HashSet;

pub(super) fn plugin(app: &mut App) {
    app.add_message::<Edit>()
        .init_resource::<Corrections>()
        .add_systems(Update, undo_with_the_stick.in_set(ControllerSystems::Use))
        .add_systems(Update, undo_with_the_keys.in_set(AppSystems::Input))
        .add_systems(
            Update,
            (start_afresh.run_if(on_message::<ModelOpened>), apply_edits).chain().in_set(AppSystems::Change),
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
#[derive(Resource, Default)]
pub struct Corrections {
    pub history: History,
    pub refused: Option<CorrectionError>,
}

/// A newly opened model has no corrections to undo.
fn start_afresh(mut corrections: ResMut<Corrections>) {
    *corrections = Corrections::default();
}

/// The frame's edits, in order, as one change of the model.
fn apply_edits(mut edits: MessageReader<Edit>, mut change: ChangeModel, mut corrections: ResMut<Corrections>) {
    if edits.is_empty() {
        return;
    }
    change.edit(|model| {
        let Corrections { history, refused } = &mut *corrections;
        let mut any = false;
        for edit in edits.read() {
            let done = match edit.clone() {
                Edit::Apply(correction) => match history.apply(model, correction) {
                    Ok(()) => true,
                    Err(e) => {
                        warn!("a correction refused: {e}");
                        *refused = Some(e);
                        false
                    }
                },
                Edit::Undo => history.undo(model),
                Edit::Redo => history.redo(model),
            };
            if done {
                *refused = None;
            }
            any |= done;
        }
        any
    });
}
