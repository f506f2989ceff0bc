//! The history plugin: applies corrections to the current model, undoes and redoes them (asked for
//! by buttons, keys, or a controller's stick pushed left or right), and sends [`ModelChanged`] with a
//! new revision after each, so the analyses run again.

use crate::controllers::Controller;
use crate::model::{AppSystems, ControllerSystems, CurrentModel, ModelChanged, ModelOpened, SharedSolid};
use bevy::prelude::*;
use printready_core::corrections::{Correction, History};
use std::collections::HashSet;

pub fn plugin(app: &mut App) {
    app.add_message::<Edit>()
        .init_resource::<Corrections>()
        .add_systems(Update, undo_with_the_stick.in_set(ControllerSystems::Use))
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
    pub refused: Option<String>,
}

/// A newly opened model has no corrections to undo.
fn start_afresh(mut corrections: ResMut<Corrections>) {
    *corrections = Corrections::default();
}

fn apply_edits(
    mut edits: MessageReader<Edit>,
    current: Option<ResMut<CurrentModel>>,
    mut corrections: ResMut<Corrections>,
    mut changed: MessageWriter<ModelChanged>,
) {
    let Some(mut current) = current else { return };
    let mut any = false;
    for edit in edits.read() {
        let Corrections { history, refused } = &mut *corrections;
        let done = match edit.clone() {
            Edit::Apply(correction) => match history.apply(&mut current.model, correction) {
                Ok(()) => true,
                Err(e) => {
                    *refused = Some(e.to_string());
                    false
                }
            },
            Edit::Undo => history.undo(&mut current.model),
            Edit::Redo => history.redo(&mut current.model),
        };
        if done {
            *refused = None;
        }
        any |= done;
    }
    if any {
        current.revision += 1;
        current.solid = SharedSolid::default();
        changed.write(ModelChanged { revision: current.revision });
    }
}
