//! The model drawn: a flat-shaded mesh in its material colours at print size, built anew for each
//! revision in the background (the one before stays shown until it is ready). The steps repaint
//! its colours (see `view::paint`).

use super::background::{AnalysisThreads, Background};
use super::current::{CurrentModel, ModelChanged, Profile};
use super::placement::{InWorkspace, ModelPlacement, Workspace};
use crate::palette;
use crate::schedule::AppSystems;
use bevy::asset::RenderAssetUsages;
use bevy::mesh::PrimitiveTopology;
use bevy::prelude::*;
use printready_core::Model;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<MeshBuilding>().add_systems(
        Update,
        (place_model.run_if(on_message::<ModelChanged>), show_model).chain().in_set(AppSystems::Show),
    );
}

/// The entity that shows the model, and the revision it shows: the one before stays until the
/// mesh of a new one is built.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
#[require(InWorkspace)]
pub struct ModelView {
    pub revision: u64,
}

/// The mesh of the current revision, built on the async compute pool: three corners a triangle
/// for a million triangles is more than a frame's work.
pub type MeshBuilding = Background<Mesh>;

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

/// Places the new revision at once (cheap) and starts building its mesh.
fn place_model(
    mut commands: Commands,
    current: Res<CurrentModel>,
    (profile, workspace, threads): (Res<Profile>, Res<Workspace>, Res<AnalysisThreads>),
    mut building: ResMut<MeshBuilding>,
) {
    commands.insert_resource(ModelPlacement::new(current.model(), current.bounds(), &profile.0, &workspace));
    let model = current.shared();
    building.start(current.revision(), *threads, move || build_mesh(&model));
}

/// The built mesh of the current revision in place of the one shown.
fn show_model(
    mut commands: Commands,
    current: Option<Res<CurrentModel>>,
    placement: Option<Res<ModelPlacement>>,
    mut building: ResMut<MeshBuilding>,
    views: Query<Entity, With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let revision = current.map(|c| c.revision());
    if !building.finish(revision) {
        return;
    }
    let (Some(revision), Some(placement), Some((_, mesh))) = (revision, placement, building.result.take()) else {
        return;
    };
    for view in &views {
        commands.entity(view).despawn();
    }
    commands.spawn((
        Name::new("model"),
        ModelView { revision },
        Mesh3d(meshes.add(mesh)),
        MeshMaterial3d(materials.add(model_material())),
        placement.transform,
        Visibility::default(),
    ));
}
