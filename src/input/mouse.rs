//! The mouse drives one [`Controller`] on a flat screen: its tip where the cursor meets the model,
//! the left button its trigger.

use super::controller::{Controller, ControllerSystems};
use super::simulator::simulating;
use crate::model::placement::ModelPlacement;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::input::EguiWantsInput;

pub(super) fn plugin(app: &mut App) {
    // In the simulator the mouse drives the simulated hands instead.
    app.add_systems(Startup, spawn_mouse_controller.run_if(not(simulating)))
        .add_systems(Update, drive_from_mouse.run_if(not(simulating)).in_set(ControllerSystems::Read));
}

/// The controller the mouse drives (its pointer is the cursor itself).
#[derive(Component)]
pub struct MouseController;

fn spawn_mouse_controller(mut commands: Commands) {
    commands.spawn((MouseController, Controller::default()));
}

/// Puts the mouse's controller tip where the cursor meets the model (or far behind it when the
/// cursor is off the model), and its trigger on the left button unless the panel has the pointer.
fn drive_from_mouse(
    buttons: Option<Res<ButtonInput<MouseButton>>>,
    panel: Option<Res<EguiWantsInput>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    cameras: Query<(&Camera, &GlobalTransform), With<Camera3d>>,
    placement: Option<Res<ModelPlacement>>,
    mut controllers: Query<(&mut Controller, &mut Transform), With<MouseController>>,
) {
    let Ok((mut controller, mut transform)) = controllers.single_mut() else { return };
    let ray = windows.single().ok().and_then(|w| w.cursor_position()).and_then(|cursor| {
        let (camera, at) = cameras.iter().find(|(c, _)| c.is_active)?;
        camera.viewport_to_world(at, cursor).ok()
    });
    if let Some(ray) = ray {
        let tip = placement.and_then(|p| p.pick(ray)).map_or(ray.origin + *ray.direction * 10.0, |(at, _)| at);
        *transform = Transform::from_translation(tip).looking_to(*ray.direction, Vec3::Y);
    }
    let over_panel = panel.is_some_and(|p| p.wants_any_pointer_input());
    let pressed = buttons.is_some_and(|b| b.pressed(MouseButton::Left));
    // A press that starts over the panel belongs to the panel until it is released.
    if !controller.trigger && over_panel {
        return;
    }
    controller.trigger = pressed;
}
