//! The strength step: the core's strength analysis drawn on the model, and the cross-section
//! viewer that cuts the model open to look inside.

pub mod analysis;
pub mod cross_section;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((analysis::plugin, cross_section::plugin));
}
