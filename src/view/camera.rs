//! The camera: a view of the model on the flat screen, framed to its size when it is
//! opened, with light and the build plate under it, ruled in 10 mm squares at print size. The
//! right mouse button orbits, the middle one pans and the wheel zooms. In the simulator it looks
//! through the simulated head instead. In the headset's room (and the simulator's) the room's
//! lights light it and the room says how big the plate is.

use crate::input::simulator::{SimulatedHead, simulating};
use crate::model::current::ModelOpened;
use crate::model::placement::{InWorkspace, Workspace};
use crate::model::room::{BuildPlate, Room};
use crate::palette;
use crate::schedule::AppSystems;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Startup, (spawn_camera_and_plate, spawn_light.run_if(not(resource_exists::<Room>))))
        .add_systems(
            Update,
            (frame_model, orbit_with_mouse, place_camera).chain().run_if(not(simulating)).in_set(AppSystems::Show),
        )
        // In the simulator the camera is the simulated head's eyes.
        .add_systems(Update, look_through_the_head.run_if(simulating).in_set(AppSystems::Show))
        .init_gizmo_group::<PlateGizmos>()
        .add_systems(
            Update,
            (size_the_plate.run_if(resource_exists_and_changed::<Room>), draw_grid).in_set(AppSystems::Show),
        );
}

/// The camera looks at `target` from `distance` away, turned `yaw` about the vertical and raised
/// `pitch` above the horizon (radians).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct ViewCamera {
    target: Vec3,
    distance: f32,
    yaw: f32,
    pitch: f32,
}

/// The view before a model is opened (each model opened is framed from it).
impl Default for ViewCamera {
    fn default() -> Self {
        ViewCamera { target: Vec3::new(0.0, 0.03, 0.0), distance: 0.25, yaw: 0.51, pitch: 0.36 }
    }
}

/// The side of a grid square on the plate: 10 mm, so a child can measure the print.
pub const GRID_M: f32 = 0.01;

/// The grid's own gizmo group: hidden behind the model, where the balance's marks show through.
#[derive(Default, Reflect, GizmoConfigGroup)]
struct PlateGizmos;

/// The plate's mesh.
#[derive(Component)]
struct Plate;

/// The plate's side: the room's in the headset and the simulator, else the default's.
fn plate_side(room: Option<&Room>) -> f32 {
    room.map_or(BuildPlate::default(), |room| room.plate).side_m
}

fn plate_mesh(side: f32) -> Mesh {
    Plane3d::default().mesh().size(side, side).into()
}

/// A plate of the room's side when the room changes.
fn size_the_plate(room: Res<Room>, plates: Query<&Mesh3d, With<Plate>>, mut meshes: ResMut<Assets<Mesh>>) {
    // The mesh, not the transform, which moves and scales with the workspace.
    for plate in &plates {
        if let Some(mut mesh) = meshes.get_mut(&plate.0) {
            *mesh = plate_mesh(room.plate.side_m);
        }
    }
}

/// The grid on the plate, which stands in the workspace (on a table in the headset).
fn draw_grid(workspace: Res<Workspace>, room: Option<Res<Room>>, mut gizmos: Gizmos<PlateGizmos>) {
    let cells = (plate_side(room.as_deref()) / GRID_M).round() as u32;
    let Workspace(place) = *workspace;
    let flat = Isometry3d::new(
        place.transform_point(Vec3::new(0.0, 0.0001, 0.0)),
        place.rotation * Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2),
    );
    let square = Vec2::splat(GRID_M * place.scale.x);
    gizmos.grid(flat, UVec2::splat(cells), square, palette::GRID);
}

fn spawn_camera_and_plate(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Name::new("build plate"),
        Plate,
        Mesh3d(meshes.add(plate_mesh(BuildPlate::default().side_m))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: palette::PLATE,
            perceptual_roughness: 0.95,
            ..default()
        })),
        Transform::from_xyz(0.0, -0.0002, 0.0),
        InWorkspace,
    ));
    commands.spawn((
        ViewCamera::default(),
        Camera3d::default(),
        // The simulator's legend is drawn over this camera's picture.
        IsDefaultUiCamera,
    ));
}

/// The flat screen's light, from above and to the right of the camera's start.
fn spawn_light(mut commands: Commands) {
    commands.spawn((
        DirectionalLight { illuminance: 3000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(0.3, 1.0, 0.5).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight { brightness: 150.0, ..default() });
}

/// Frames a model when it is opened (corrections keep the view the child chose): from the front
/// and above, far enough to see all of it, where the workspace has it (in the headset, the window
/// shows the table as someone beside the child would see it).
fn frame_model(workspace: Res<Workspace>, mut opened: MessageReader<ModelOpened>, mut cameras: Query<&mut ViewCamera>) {
    let Some(ModelOpened { size, .. }) = opened.read().last() else { return };
    let Workspace(place) = *workspace;
    for mut view in &mut cameras {
        let target = place.transform_point(Vec3::new(0.0, size.y.max(1e-3) / 2.0, 0.0));
        *view = ViewCamera { target, distance: framing_distance(*size, &workspace), ..*view };
    }
}

/// How far from its middle the camera sees a model of `size` (in metres, as shown) when it is
/// opened: all of it, in the workspace's scale.
pub fn framing_distance(size: Vec3, workspace: &Workspace) -> f32 {
    size.max(Vec3::splat(1e-3)).length() * 1.6 * workspace.0.scale.x
}

fn orbit_with_mouse(
    buttons: Option<Res<ButtonInput<MouseButton>>>,
    motion: Option<Res<AccumulatedMouseMotion>>,
    scroll: Option<Res<AccumulatedMouseScroll>>,
    panel: Option<Res<EguiWantsInput>>,
    mut cameras: Query<(&mut ViewCamera, &Transform)>,
) {
    let (Some(buttons), Some(motion), Some(scroll)) = (buttons, motion, scroll) else { return };
    if panel.is_some_and(|p| p.wants_any_pointer_input()) {
        return;
    }
    for (mut view, transform) in &mut cameras {
        if buttons.pressed(MouseButton::Right) {
            view.yaw -= motion.delta.x * 0.01;
            view.pitch = (view.pitch + motion.delta.y * 0.01).clamp(-0.2, 1.5);
        }
        if buttons.pressed(MouseButton::Middle) {
            let pan = (transform.right() * -motion.delta.x + transform.up() * motion.delta.y) * view.distance * 0.002;
            view.target += pan;
        }
        let notches = match scroll.unit {
            MouseScrollUnit::Line => scroll.delta.y,
            MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
        };
        view.distance = (view.distance * 0.9f32.powf(notches)).clamp(0.02, 2.0);
    }
}

fn look_through_the_head(
    head: Query<&Transform, (With<SimulatedHead>, Without<ViewCamera>)>,
    mut cameras: Query<&mut Transform, With<ViewCamera>>,
) {
    let Ok(head) = head.single() else { return };
    for mut camera in &mut cameras {
        *camera = *head;
    }
}

fn place_camera(mut cameras: Query<(&ViewCamera, &mut Transform), Changed<ViewCamera>>) {
    for (view, mut transform) in &mut cameras {
        let from = Vec3::new(view.yaw.sin() * view.pitch.cos(), view.pitch.sin(), view.yaw.cos() * view.pitch.cos());
        *transform = Transform::from_translation(view.target + from * view.distance).looking_at(view.target, Vec3::Y);
    }
}
