//! The balance step: the core's balance analysis, the model dropped in the physics to see it stand
//! or fall, and the marks drawn on the model.

pub mod analysis;
pub mod marks;
pub mod simulation;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((analysis::plugin, simulation::plugin, marks::plugin));
}
