//! The model drawn: a flat-shaded mesh in its material colours at print size, built anew for each
//! revision. The steps repaint its colours (see `view::paint`).

use super::current::{CurrentModel, ModelChanged, Profile};
use super::placement::{InWorkspace, ModelPlacement, Workspace};
use crate::palette;
use crate::schedule::AppSystems;
use bevy::asset::RenderAssetUsages;
use bevy::mesh::PrimitiveTopology;
use bevy::prelude::*;
use printready_core::Model;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, show_model.run_if(on_message::<ModelChanged>).in_set(AppSystems::Show));
}

/// The entity that shows the model.
#[derive(Component)]
#[require(InWorkspace)]
pub struct ModelView;

/// Each triangle's material colour (light grey without one), as the mesh's vertex colours take it.
pub fn own_colours(model: &Model) -> Vec<[f32; 4]> {
    model
        .triangles
        .iter()
        .map(|t| {
            let [r, g, b] =
                t.material.and_then(|m| model.materials.get(m as usize)).map_or(palette::NO_MATERIAL, |m| m.color);
            [r, g, b, 1.0]
        })
        .collect()
}

/// A flat-shaded mesh: three corners per triangle, each with the face normal and its colour.
pub fn build_mesh(model: &Model) -> Mesh {
    let n = model.triangles.len() * 3;
    let (mut positions, mut normals, mut colors) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for (tri, colour) in model.triangles.iter().zip(own_colours(model)) {
        let [a, b, c] = tri.vertices.map(|v| model.positions[v as usize].as_vec3());
        let normal = (b - a).cross(c - a).normalize_or_zero().to_array();
        for p in [a, b, c] {
            positions.push(p.to_array());
            normals.push(normal);
            colors.push(colour);
        }
    }
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
        .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colors)
}

/// The material every model mesh is drawn with: its colours are the mesh's own.
pub fn model_material() -> StandardMaterial {
    StandardMaterial {
        base_color: Color::WHITE,
        perceptual_roughness: 0.8,
        double_sided: true,
        cull_mode: None,
        ..default()
    }
}

fn show_model(
    mut commands: Commands,
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    workspace: Res<Workspace>,
    views: Query<Entity, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    for view in &views {
        commands.entity(view).despawn();
    }
    let model = current.model();
    let placement = ModelPlacement::new(model, &profile.0, &workspace);
    let transform = placement.transform;
    commands.insert_resource(placement);
    commands.spawn((
        ModelView,
        Mesh3d(meshes.add(build_mesh(model))),
        MeshMaterial3d(materials.add(model_material())),
        transform,
        Visibility::default(),
    ));
}
