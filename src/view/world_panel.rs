//! The world panel: in the headset the flat screen's egui panel is drawn into a picture on a
//! quad beside the model, and a controller pointed at the quad is its mouse: where the
//! controller's ray meets the quad is the pointer, its trigger the button. A press that starts on
//! the panel belongs to the panel until it is let go, so the tools never see it.

use crate::input::controller::{Controller, ControllerSystems};
use crate::input::mouse::MouseController;
use crate::model::room::Room;
use crate::palette;
use crate::schedule::AppSystems;
use crate::third_party;
use bevy::camera::RenderTarget;
use bevy::camera::visibility::RenderLayers;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::light::NotShadowCaster;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy_egui::input::EguiInputEvent;
use bevy_egui::{EguiContext, PrimaryEguiContext, egui};
use std::collections::HashMap;

/// The panel's picture in pixels (egui points). The room says how big the panel is in the world:
/// its default, 36 by 28.8 cm, is 2,500 pixels a metre, so egui's 14-pixel text is 5.6 mm tall,
/// easy to read at arm's length.
pub const PANEL_PIXELS: UVec2 = UVec2::new(900, 720);
/// How far a controller's ray reaches for the panel.
const POINTER_REACH_M: f32 = 3.0;

pub fn plugin(app: &mut App) {
    third_party::egui::context_on_a_panel_camera(app);
    app.register_type::<WorldPanel>()
        .init_resource::<PanelPointer>()
        .add_systems(Startup, spawn_panel)
        .add_systems(Update, hang_panel.run_if(resource_changed::<Room>).in_set(AppSystems::Show))
        .add_systems(Update, point_at_panel.in_set(ControllerSystems::Route))
        .add_systems(Update, draw_pointer.run_if(resource_exists::<GizmoConfigStore>).in_set(AppSystems::Show));
}

/// The quad the panel is shown on, its size in the world, and the egui context (the panel
/// camera) drawn on it.
#[derive(Component, Reflect, Clone, Copy, Debug)]
#[reflect(Component)]
pub struct WorldPanel {
    pub context: Entity,
    pub size_m: Vec2,
}

/// Where a controller points at the panel, if one does: the controller, the point in the world and
/// the pointer's position on the panel in egui points.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct PanelPointer(pub Option<(Entity, Vec3, Vec2)>);

fn spawn_panel(
    room: Res<Room>,
    mut commands: Commands,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let image =
        images.add(Image::new_target_texture(PANEL_PIXELS.x, PANEL_PIXELS.y, TextureFormat::Rgba8UnormSrgb, None));
    // A trigger is pulled and let go more slowly than a mouse button: a press of up to two seconds
    // is still a click (egui's own limit is 0.8 s).
    let mut egui_context = EguiContext::default();
    egui_context.get_mut().options_mut(|o| o.input_options.max_click_duration = 2.0);
    let context = commands
        .spawn((
            PrimaryEguiContext,
            egui_context,
            Camera3d::default(),
            Camera { order: -1, clear_color: ClearColorConfig::Custom(palette::WORLD_PANEL_BACKGROUND), ..default() },
            RenderTarget::Image(image.clone().into()),
            RenderLayers::none(),
        ))
        .id();
    commands.spawn((
        Name::new("world panel"),
        WorldPanel { context, size_m: room.panel.size_m },
        Mesh3d(meshes.add(panel_mesh(room.panel.size_m))),
        MeshMaterial3d(materials.add(StandardMaterial { base_color_texture: Some(image), unlit: true, ..default() })),
        room.panel.transform(),
        NotShadowCaster,
    ));
}

fn panel_mesh(size_m: Vec2) -> Mesh {
    Plane3d::new(Vec3::Z, size_m / 2.0).mesh().into()
}

/// The panel where the room hangs it, as big as it says.
fn hang_panel(
    room: Res<Room>,
    mut panels: Query<(&mut WorldPanel, &mut Transform, &Mesh3d)>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    for (mut panel, mut transform, mesh) in &mut panels {
        *transform = room.panel.transform();
        if panel.size_m != room.panel.size_m
            && let Some(mut mesh) = meshes.get_mut(&mesh.0)
        {
            *mesh = panel_mesh(room.panel.size_m);
        }
        panel.size_m = room.panel.size_m;
    }
}

/// Where a ray from `origin` along `direction` meets the front of a panel `size_m` big placed at
/// `panel`, in egui points from the panel's top left corner.
pub fn panel_point(panel: &Transform, size_m: Vec2, origin: Vec3, direction: Vec3) -> Option<(Vec3, Vec2)> {
    let to_panel = panel.rotation.inverse();
    let (from, along) = (to_panel * (origin - panel.translation), to_panel * direction);
    // The front faces +Z: the ray must start in front and go towards it.
    if from.z <= 0.0 || along.z >= 0.0 {
        return None;
    }
    let distance = -from.z / along.z;
    let on = from + along * distance;
    let uv = Vec2::new(on.x / size_m.x + 0.5, 0.5 - on.y / size_m.y);
    let inside = (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y);
    (inside && distance * direction.length() <= POINTER_REACH_M)
        .then(|| (origin + direction * distance, uv * PANEL_PIXELS.as_vec2()))
}

/// Feeds the panel from the controller pointed at it: the pointer where its ray meets the panel,
/// the trigger as the button. A press that starts on the panel is kept from the tools.
fn point_at_panel(
    panels: Query<(&WorldPanel, &Transform)>,
    mut controllers: Query<(Entity, &mut Controller, &Transform), Without<MouseController>>,
    mut pointer: ResMut<PanelPointer>,
    mut events: MessageWriter<EguiInputEvent>,
    mut pressed_before: Local<HashMap<Entity, bool>>,
    mut held_by: Local<Option<Entity>>,
    mut last_point: Local<Vec2>,
) {
    let Ok((panel, at)) = panels.single() else { return };
    let mut pointed = None;
    // Whether the panel's button goes down (true) or up (false) this frame.
    let mut button = None;
    for (entity, mut controller, transform) in &mut controllers {
        let pressed = controller.trigger;
        let was_pressed = pressed_before.insert(entity, pressed).unwrap_or(false);
        // The controller holding a press keeps the pointer; otherwise the first one aimed at it.
        if *held_by == Some(entity) || (held_by.is_none() && pointed.is_none()) {
            let hit = panel_point(at, panel.size_m, transform.translation, *transform.forward());
            pointed = hit.map(|(world, point)| (entity, world, point)).or(pointed);
        }
        let on_panel = pointed.is_some_and(|(e, _, _)| e == entity);
        if pressed && !was_pressed && on_panel && held_by.is_none() {
            *held_by = Some(entity);
            button = Some(true);
        }
        if *held_by == Some(entity) {
            if !pressed {
                *held_by = None;
                button = Some(false);
            }
            controller.trigger = false;
        }
    }
    // The button goes down and up where the panel was last pointed at, a press let go off it too.
    if let Some((_, _, point)) = pointed {
        *last_point = point;
    }
    if pointed != pointer.0 {
        let event = match pointed {
            Some((_, _, point)) => egui::Event::PointerMoved(egui::pos2(point.x, point.y)),
            None => egui::Event::PointerGone,
        };
        events.write(EguiInputEvent { context: panel.context, event });
        pointer.0 = pointed;
    }
    if let Some(pressed) = button {
        let point = *last_point;
        events.write(EguiInputEvent {
            context: panel.context,
            event: egui::Event::PointerButton {
                pos: egui::pos2(point.x, point.y),
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            },
        });
    }
}

/// The ray from the pointing controller to the panel, and a dot where it meets it.
fn draw_pointer(pointer: Res<PanelPointer>, controllers: Query<&Transform, With<Controller>>, mut gizmos: Gizmos) {
    let Some((entity, at, _)) = pointer.0 else { return };
    let Ok(controller) = controllers.get(entity) else { return };
    gizmos.line(controller.translation, at, palette::POINTER);
    gizmos.sphere(Isometry3d::from_translation(at), 0.004, palette::POINTER);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::room::PanelPlace;

    const SIZE: Vec2 = Vec2::new(0.36, 0.288);

    #[test]
    fn a_ray_at_the_panel_points_where_it_meets_it() {
        let panel = Transform::from_xyz(1.0, 1.0, -1.0);
        let centre = panel_point(&panel, SIZE, Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Z);
        assert_eq!(centre, Some((Vec3::new(1.0, 1.0, -1.0), Vec2::new(450.0, 360.0))));
        // A quarter of the panel's width right and height up: three quarters across, a quarter down.
        let (_, point) = panel_point(&panel, SIZE, Vec3::new(1.09, 1.072, 0.0), Vec3::NEG_Z).unwrap();
        assert!(point.abs_diff_eq(Vec2::new(675.0, 180.0), 1e-3), "{point}");
        // Beside it, from behind, pointing away, or too far: nothing.
        assert_eq!(panel_point(&panel, SIZE, Vec3::new(1.3, 1.0, 0.0), Vec3::NEG_Z), None);
        assert_eq!(panel_point(&panel, SIZE, Vec3::new(1.0, 1.0, -2.0), Vec3::Z), None);
        assert_eq!(panel_point(&panel, SIZE, Vec3::new(1.0, 1.0, 0.0), Vec3::Z), None);
        assert_eq!(panel_point(&panel, SIZE, Vec3::new(1.0, 1.0, 4.0), Vec3::NEG_Z), None);
    }

    #[test]
    fn the_panel_faces_the_user() {
        let place = PanelPlace::default();
        let panel = place.transform();
        let (_, point) = panel_point(&panel, place.size_m, place.facing_m, panel.translation - place.facing_m)
            .expect("seen from the eyes");
        assert!(point.abs_diff_eq(PANEL_PIXELS.as_vec2() / 2.0, 1e-2), "{point}");
    }
}
