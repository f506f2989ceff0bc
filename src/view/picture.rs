//! The class report's pictures (`--picture`): the model alone in a small window, no panels. No one
//! watches the window between pictures, so it draws nothing while the model is analysed, nor
//! while the frame a picture is taken of is captured: under software rendering those frames would
//! take the cores the analyses need. A picture shown at
//! thumbnail size is drawn without multisampling, and with one shadow map reaching just past the
//! model where the screen has a cascade of four. Each frame is drawn as it is made and waits for
//! what it needs compiled (the app's render settings), so a picture is taken the second frame
//! after the work is done: the first puts the step's colours on.

use super::background_work::BackgroundWork;
use super::camera::{ViewCamera, framing_distance};
use super::screenshot::SettleFrames;
use crate::model::current::ModelOpened;
use crate::model::placement::Workspace;
use crate::schedule::AppSystems;
use bevy::light::{CascadeShadowConfig, CascadeShadowConfigBuilder, DirectionalLightShadowMap};
use bevy::prelude::*;
use bevy::render::view::screenshot::Capturing;

/// The model alone, no panels: a picture for the class report.
#[derive(Resource)]
pub struct PictureOnly;

/// The shadow map's side, in texels, for a 480 by 360 picture.
const SHADOW_MAP_SIZE: usize = 1024;

pub fn plugin(app: &mut App) {
    app.insert_resource(PictureOnly)
        .insert_resource(SettleFrames(2))
        .insert_resource(DirectionalLightShadowMap { size: SHADOW_MAP_SIZE })
        .add_systems(Update, (no_multisampling, shadows_to_the_model, draw_only_when_idle).in_set(AppSystems::Show));
}

fn no_multisampling(mut commands: Commands, cameras: Query<Entity, Added<ViewCamera>>) {
    for camera in &cameras {
        commands.entity(camera).insert(Msaa::Off);
    }
}

/// One shadow map, from the camera to the far side of the model just opened (a metre at least:
/// the map starts a tenth of one from the camera).
fn shadows_to_the_model(
    mut commands: Commands,
    mut opened: MessageReader<ModelOpened>,
    workspace: Res<Workspace>,
    lights: Query<Entity, With<DirectionalLight>>,
) {
    let Some(ModelOpened { size, .. }) = opened.read().last() else { return };
    let reach = (framing_distance(*size, &workspace) * 2.0).max(1.0);
    for light in &lights {
        commands.entity(light).insert(one_shadow_cascade(reach));
    }
}

fn one_shadow_cascade(reach_m: f32) -> CascadeShadowConfig {
    CascadeShadowConfigBuilder { num_cascades: 1, maximum_distance: reach_m, ..default() }.build()
}

/// Draws once the model is analysed and painted, until the renderer has the frame a picture is
/// taken of: the frames until it is saved need not be drawn.
fn draw_only_when_idle(
    running: BackgroundWork,
    capturing: Query<(), With<Capturing>>,
    mut cameras: Query<&mut Camera, With<ViewCamera>>,
) {
    let drawn = !running.any() && capturing.is_empty();
    for mut camera in &mut cameras {
        camera.is_active = drawn;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::screenshot::{self, ScreenshotRequest};
    use bevy::render::view::screenshot::Screenshot;

    #[test]
    fn the_view_is_not_drawn_while_a_picture_of_it_is_being_captured() {
        let mut app = crate::headless_app(None);
        app.add_plugins(plugin);
        let camera = app.world_mut().spawn((ViewCamera::default(), Camera::default())).id();
        let drawn = |app: &mut App| {
            app.update();
            app.world().get::<Camera>(camera).unwrap().is_active
        };
        assert!(drawn(&mut app), "nothing runs: drawn");
        let capture = app.world_mut().spawn(Capturing).id();
        assert!(!drawn(&mut app), "the frame is captured: not drawn");
        app.world_mut().despawn(capture);
        assert!(drawn(&mut app), "saved: drawn again");
    }

    #[test]
    fn a_picture_for_the_report_is_taken_the_second_frame_after_the_work_is_done() {
        let mut app = crate::headless_app(None);
        app.add_plugins((screenshot::plugin, plugin)).insert_resource(ScreenshotRequest("unsaved.png".into()));
        let shots = |app: &mut App| {
            app.update();
            app.world_mut().query::<&Screenshot>().iter(app.world()).count()
        };
        assert_eq!(shots(&mut app), 0);
        assert_eq!(shots(&mut app), 1);
    }
}
