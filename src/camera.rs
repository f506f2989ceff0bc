//! The camera plugin: a view of the model on the flat screen, framed to its size, with light and
//! the build plate under it.

use crate::model::{CurrentModel, ModelChanged, Profile, display_scale};
use bevy::prelude::*;

pub fn plugin(app: &mut App) {
    app.add_systems(Startup, spawn_camera_and_light)
        .add_systems(Update, frame_model.run_if(on_message::<ModelChanged>));
}

#[derive(Component)]
struct ViewCamera;

/// The build plate: a 25 cm square, larger than any print the target size allows by default.
const PLATE_M: f32 = 0.25;

fn spawn_camera_and_light(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(PLATE_M, PLATE_M))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.32, 0.34, 0.38),
            perceptual_roughness: 0.95,
            ..default()
        })),
        Transform::from_xyz(0.0, -0.0002, 0.0),
    ));
    commands.spawn((
        ViewCamera,
        Camera3d::default(),
        Transform::from_xyz(0.15, 0.12, 0.2).looking_at(Vec3::new(0.0, 0.03, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 3000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(0.3, 1.0, 0.5).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight { brightness: 150.0, ..default() });
}

/// Points the camera at the model from the front and above, far enough to see all of it.
fn frame_model(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    mut cameras: Query<&mut Transform, With<ViewCamera>>,
) {
    let model = &current.model;
    let scale = display_scale(model, &profile.0);
    let (lo, hi) = model.bounds();
    let size = ((hi - lo).as_vec3() * scale).max(Vec3::splat(1e-3));
    let target = Vec3::new(0.0, size.y / 2.0, 0.0);
    let distance = size.length() * 1.3;
    for mut transform in &mut cameras {
        *transform = Transform::from_translation(target + Vec3::new(0.45, 0.35, 0.8).normalize() * distance)
            .looking_at(target, Vec3::Y);
    }
}
