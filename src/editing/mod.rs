//! The editing layer: the history of corrections with undo and redo, the autosave that keeps them
//! through a crash, and the tools that make corrections from the controllers and the panel.

pub mod autosave;
pub mod history;
pub mod tools;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((history::plugin, autosave::plugin, tools::plugin));
}
