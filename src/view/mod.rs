//! The views layer: the model painted in its step's colours and the grab that moves it (both run
//! in the headless tests), then what needs a window: the camera and the plate, the panels, the
//! world panel in the headset, the simulator's window, the `--screenshot` mode and the class
//! report's pictures.

pub mod background_work;
pub mod camera;
pub mod demo;
pub mod grab;
pub mod inspector;
pub mod paint;
pub mod panel;
pub mod picture;
pub mod room;
pub mod screenshot;
pub mod simulator;
pub mod thumbnails;
pub mod world_panel;

use bevy::prelude::*;

/// What the app shows and how the model is moved, with or without a window; the words it shows
/// them in are English unless the app was given another language's.
pub(super) fn plugin(app: &mut App) {
    app.init_resource::<crate::text::lang::Texts>().add_plugins((paint::plugin, grab::plugin));
}

/// What needs a window to draw in.
pub(super) fn window_plugin(app: &mut App) {
    app.add_plugins((camera::plugin, panel::plugin, screenshot::plugin, thumbnails::plugin));
}
