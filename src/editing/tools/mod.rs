//! The tools: one plugin per correction (`strut`, `thicken`, `delete_component`, `pedestal`,
//! `flatten_ground`), each a system over the core command of that name. The first three use the
//! press-move-release [`gesture`] of any controller; the last two are sliders in the panel,
//! previewed live as a [`draft::Draft`].

pub mod delete_component;
pub mod draft;
pub mod flatten_ground;
pub mod gesture;
pub mod pedestal;
pub mod strut;
pub mod thicken;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((gesture::plugin, strut::plugin, thicken::plugin, delete_component::plugin)).add_plugins((
        draft::plugin,
        pedestal::plugin,
        flatten_ground::plugin,
    ));
}
