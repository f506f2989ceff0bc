//! The model layer: the file opened, the one current model with its revision (changed only
//! through [`current::ChangeModel`]), where it stands in the world and how it is drawn, the work
//! done in the background for a revision, and the class's models on disk.

pub mod background;
pub mod current;
pub mod library;
pub mod load;
pub mod mesh;
pub mod placement;
pub mod room;
pub mod source;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((
        current::plugin,
        background::plugin,
        load::plugin,
        placement::plugin,
        mesh::plugin,
        library::plugin,
    ));
}
