//! The headset's room drawn: the table (a top on four legs), the floor, the lights, from the
//! room's scene file (`model::room`), drawn again whenever the file changes. The world panel and
//! the plate follow the room in their own modules.

use crate::model::room::{Room, RoomLight, Table};
use crate::palette;
use crate::schedule::AppSystems;
use bevy::light::NotShadowCaster;
use bevy::prelude::*;

pub fn plugin(app: &mut App) {
    app.add_systems(Update, furnish.run_if(resource_changed::<Room>).in_set(AppSystems::Show));
}

/// What the room's drawing is made of, to take away when the room changes.
#[derive(Component)]
struct Furniture;

/// How thick the table's top is, and how thick its legs.
const TOP_THICKNESS_M: f32 = 0.03;
const LEG_M: f32 = 0.05;

/// Takes the room's furniture away and puts the room's in its place.
fn furnish(
    room: Res<Room>,
    furniture: Query<Entity, (With<Furniture>, Without<ChildOf>)>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut commands: Commands,
) {
    for entity in &furniture {
        commands.entity(entity).despawn();
    }
    let matte = |colour: Color| StandardMaterial { base_color: colour, perceptual_roughness: 0.9, ..default() };
    let wood = materials.add(matte(palette::TABLE));
    let Table { height_m, top_m, centre_m } = room.table;
    let top = meshes.add(Cuboid::new(top_m.x, TOP_THICKNESS_M, top_m.y));
    let leg = meshes.add(Cuboid::new(LEG_M, height_m - TOP_THICKNESS_M, LEG_M));
    // The table entity stands where its top's surface is; the legs reach down to the floor.
    let leg_at = |x: f32, z: f32| {
        let inset = (top_m - Vec2::splat(LEG_M)) / 2.0;
        Vec3::new(x * inset.x, -(height_m + TOP_THICKNESS_M) / 2.0, z * inset.y)
    };
    commands
        .spawn((
            Name::new("table"),
            Furniture,
            room.table,
            Transform::from_xyz(centre_m.x, height_m, centre_m.y),
            Visibility::default(),
        ))
        .with_children(|table| {
            table.spawn((
                Mesh3d(top),
                MeshMaterial3d(wood.clone()),
                Transform::from_xyz(0.0, -TOP_THICKNESS_M / 2.0, 0.0),
            ));
            for (x, z) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                table.spawn((
                    Mesh3d(leg.clone()),
                    MeshMaterial3d(wood.clone()),
                    Transform::from_translation(leg_at(x, z)),
                ));
            }
        });
    commands.spawn((
        Name::new("floor"),
        Furniture,
        room.floor,
        Mesh3d(meshes.add(Plane3d::default().mesh().size(room.floor.size_m.x, room.floor.size_m.y))),
        MeshMaterial3d(materials.add(matte(palette::FLOOR))),
        Transform::default(),
        NotShadowCaster,
    ));
    for light in &room.lights {
        let RoomLight { from_m, towards_m, illuminance_lux, shadows } = *light;
        commands.spawn((
            Name::new("light"),
            Furniture,
            *light,
            DirectionalLight { illuminance: illuminance_lux, shadow_maps_enabled: shadows, ..default() },
            Transform::from_translation(from_m).looking_at(towards_m, Vec3::Y),
        ));
    }
    commands.insert_resource(GlobalAmbientLight { brightness: room.ambient.brightness, ..default() });
}
