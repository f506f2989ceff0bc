//! The input layer: every device the tools listen to writes a [`controller::Controller`]: the
//! mouse on a flat screen, OpenXR's hands in a headset, the simulator's keyboard-and-mouse hands,
//! and the tests directly. The tools read
//! controllers without knowing their source.

pub mod controller;
pub mod desk;
pub mod headset;
pub mod mouse;
pub mod recording;
pub mod simulator;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((controller::plugin, mouse::plugin, recording::plugin));
}
