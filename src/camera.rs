//! The camera plugin: a view of the model on the flat screen, framed to its size, with light.

use crate::model::{CurrentModel, ModelChanged, Profile, display_scale};
use bevy::prelude::*;

pub fn plugin(app: &mut App) {
    app.add_systems(Startup, spawn_camera_and_light)
        .add_systems(Update, frame_model.run_if(on_message::<ModelChanged>));
}

#[derive(Component)]
struct ViewCamera;

fn spawn_camera_and_light(mut commands: Commands) {
    commands.spawn((
        ViewCamera,
        Camera3d::default(),
        Transform::from_xyz(0.15, 0.12, 0.2).looking_at(Vec3::new(0.0, 0.03, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 8000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(0.3, 1.0, 0.5).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight { brightness: 400.0, ..default() });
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
