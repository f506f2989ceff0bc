//! The model plugin: opens models (the one named at start, then any [`OpenModel`] asks for), holds
//! the current one with its revision, sends [`ModelOpened`] and [`ModelChanged`], and shows it as a
//! flat-shaded mesh in its material colours at print size. A file that cannot be read is reported
//! and the model in hand is kept.

use bevy::asset::RenderAssetUsages;
use bevy::math::DVec3;
use bevy::mesh::PrimitiveTopology;
use bevy::prelude::*;
use printready_core::axes::UpAxis;
use printready_core::bvh::TriangleTree;
use printready_core::import::{ImportOptions, load_path};
use printready_core::solid::Solid;
use printready_core::{Model, PrintProfile};
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

pub fn plugin(app: &mut App) {
    app.add_message::<ModelChanged>()
        .add_message::<ModelOpened>()
        .add_message::<OpenModel>()
        .init_resource::<Profile>()
        .init_resource::<Workspace>()
        .init_resource::<LoadStatus>()
        .init_resource::<TriangleLimit>()
        .configure_sets(Update, (AppSystems::Input, AppSystems::Change, AppSystems::Analyse, AppSystems::Show).chain())
        .configure_sets(
            Update,
            (ControllerSystems::Read, ControllerSystems::Route, ControllerSystems::Use)
                .chain()
                .in_set(AppSystems::Input),
        )
        .add_systems(Startup, open_model_source)
        .add_systems(Update, open_models.in_set(AppSystems::Change))
        .add_systems(Update, show_model.run_if(on_message::<ModelChanged>).in_set(AppSystems::Show))
        .add_systems(Update, follow_workspace.in_set(AppSystems::Change));
}

/// The order of a frame's work, declared once: devices and panels ask for changes, the model is
/// opened or corrected, analyses start on what changed and take their results, then it is shown.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AppSystems {
    Input,
    Change,
    Analyse,
    Show,
}

/// The controllers' part of [`AppSystems::Input`]: devices write their controllers, a panel in the
/// world takes the presses aimed at it, then the tools, the grab and the stick use what is left.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerSystems {
    Read,
    Route,
    Use,
}

/// The most triangles a model the app opens may have. Measured on the 2-core machine CI runs on,
/// under lavapipe: a 998,000-triangle sphere took 47 s from start to every analysis shown and 1.9
/// GB at most (the seesaw 4.6 s and 0.5 GB); the command line checked 3,996,000 in 22 s and 1.9 GB.
/// Above two million the app would keep a child waiting minutes, so it refuses and says why.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleLimit(pub usize);

impl Default for TriangleLimit {
    fn default() -> Self {
        TriangleLimit(2_000_000)
    }
}

/// The file the app opens at start.
#[derive(Resource, Clone, Debug)]
pub struct ModelSource(pub PathBuf);

/// The print profile in force.
#[derive(Resource, Clone, Debug, Default)]
pub struct Profile(pub PrintProfile);

/// The model being worked on. `revision` increases with every change, so analyses can drop
/// results of a model that is no longer current.
#[derive(Resource, Clone, Debug)]
pub struct CurrentModel {
    pub model: Model,
    pub revision: u64,
    pub path: PathBuf,
    /// The solid of this revision, built once by whichever analysis needs it first.
    pub solid: SharedSolid,
}

/// One solid per model revision, shared by the analyses running in the background: the first to
/// ask builds it, the others wait for it rather than build their own.
#[derive(Clone, Debug, Default)]
pub struct SharedSolid(Arc<OnceLock<Solid>>);

impl SharedSolid {
    pub fn get(&self, model: &Model, profile: &PrintProfile) -> &Solid {
        self.0.get_or_init(|| Solid::build(model, profile))
    }

    /// The solid, once an analysis has built it.
    pub fn built(&self) -> Option<&Solid> {
        self.0.get()
    }
}

/// Asks to open a model file in place of the current one.
#[derive(Message, Clone, Debug, PartialEq, Eq)]
pub struct OpenModel(pub PathBuf);

/// Sent when a model file has been opened (before its [`ModelChanged`]): its history starts anew
/// and the view frames it.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct ModelOpened {
    pub path: PathBuf,
    /// Its size as shown, in metres.
    pub size: Vec3,
}

/// Sent whenever [`CurrentModel`] changes.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelChanged {
    pub revision: u64,
}

/// What the last load said: shown to the user, the model in hand is kept on an error.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub enum LoadStatus {
    #[default]
    Nothing,
    Loaded {
        warnings: Vec<String>,
    },
    Failed {
        path: PathBuf,
        message: String,
    },
}

/// The entity that shows the model.
#[derive(Component)]
#[require(InWorkspace)]
pub struct ModelView;

/// The workspace the model stands in: moved, turned and scaled by the two-hand grab in VR, the
/// identity on a flat screen.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct Workspace(pub Transform);

/// Where the shown model sits in the world: on the workspace's floor, centred over its origin, at
/// print size (a millimetre of print is a millimetre of world at the workspace's scale 1), with
/// its triangles to pick with a pointer.
#[derive(Resource)]
pub struct ModelPlacement {
    /// Metres of print per model unit.
    pub scale: f32,
    /// From model units to the world: the workspace after the placement on its floor.
    pub transform: Transform,
    pub surface: TriangleTree,
    /// The file's up axis, for the report's points.
    up: UpAxis,
    /// The model's longest side at print size.
    extent_mm: f32,
}

impl ModelPlacement {
    pub fn new(model: &Model, profile: &PrintProfile, workspace: &Workspace) -> Self {
        let scale = display_scale(model, profile);
        let on_floor = on_the_floor(model, profile);
        let corners = model.triangles.iter().map(|t| t.vertices.map(|v| model.positions[v as usize])).collect();
        ModelPlacement {
            scale,
            transform: workspace.0 * on_floor,
            surface: TriangleTree::new(corners, 0.0),
            up: model.up,
            extent_mm: (model.opened_extent as f32 * scale * 1000.0).max(1.0),
        }
    }

    /// The same placement in another workspace.
    pub fn moved(&mut self, from: &Workspace, to: &Workspace) {
        self.transform = to.0 * Transform::from_matrix(from.0.to_matrix().inverse()) * self.transform;
    }

    /// World metres per model unit: the print scale times the workspace's.
    fn world_per_unit(&self) -> f32 {
        self.transform.scale.x
    }

    /// Model units per millimetre of print.
    pub fn model_units_per_mm(&self) -> f64 {
        f64::from(1e-3 / self.scale)
    }

    /// A length of print, in millimetres, as shown in the world (the workspace scales it).
    pub fn print_length(&self, mm: f64) -> f32 {
        mm as f32 * 1e-3 * self.world_per_unit() / self.scale
    }

    pub fn to_model(&self, world: Vec3) -> DVec3 {
        self.transform.to_matrix().inverse().transform_point3(world).as_dvec3()
    }

    pub fn to_world(&self, model: DVec3) -> Vec3 {
        self.transform.transform_point(model.as_vec3())
    }

    /// A point in millimetres at print size, internal frame, in the world.
    pub fn print_point(&self, mm: DVec3) -> Vec3 {
        self.to_world(mm / (1000.0 * f64::from(self.scale)))
    }

    /// A point of the report (millimetres at print size, the file's axes) in the world.
    pub fn report_point(&self, mm: [f64; 3]) -> Vec3 {
        self.print_point(self.up.to_internal(DVec3::from_array(mm)))
    }

    /// The radius of a marker drawn on the model: `share` of its size, at least a millimetre.
    pub fn marker(&self, share: f32) -> f32 {
        self.print_length(f64::from(self.extent_mm * share)).max(0.001)
    }

    /// Where a ray in the world first meets the model, in world coordinates, and the triangle.
    pub fn pick(&self, ray: Ray3d) -> Option<(Vec3, usize)> {
        let direction = (self.transform.rotation.inverse() * *ray.direction).as_dvec3();
        let hit = self.surface.ray_hits(self.to_model(ray.origin), direction).into_iter().next()?;
        Some((ray.origin + *ray.direction * hit.distance as f32 * self.world_per_unit(), hit.triangle))
    }

    /// The triangle nearest to a point in the world, within `within` metres.
    pub fn nearest_triangle(&self, world: Vec3, within: f32) -> Option<usize> {
        let within = f64::from(within / self.world_per_unit());
        self.surface.nearest_where(self.to_model(world), within, |_| true).map(|(t, _)| t)
    }
}

fn open_model_source(source: Option<Res<ModelSource>>, mut open: MessageWriter<OpenModel>) {
    if let Some(source) = source {
        open.write(OpenModel(source.0.clone()));
    }
}

fn open_models(
    mut commands: Commands,
    mut requests: MessageReader<OpenModel>,
    current: Option<Res<CurrentModel>>,
    mut status: ResMut<LoadStatus>,
    (profile, limit): (Res<Profile>, Res<TriangleLimit>),
    mut opened: MessageWriter<ModelOpened>,
    mut changed: MessageWriter<ModelChanged>,
) {
    let Some(OpenModel(path)) = requests.read().last() else { return };
    // Revisions keep counting across files, so no result of the last file passes for this one's.
    let revision = current.map_or(0, |c| c.revision) + 1;
    let loaded = load_path(path, &ImportOptions::default()).map_err(|e| e.to_string()).and_then(|loaded| {
        let n = loaded.model.triangles.len();
        if n > limit.0 {
            return Err(format!(
                "it has {n} triangles, more than the {} the app works with at once; make it simpler in Blocks, or check it with `printready check`, which has no limit",
                limit.0
            ));
        }
        Ok(loaded)
    });
    match loaded {
        Ok(loaded) => {
            for w in &loaded.warnings {
                warn!("{}: {w}", path.display());
            }
            *status = LoadStatus::Loaded { warnings: loaded.warnings };
            let (lo, hi) = loaded.model.bounds();
            let size = (hi - lo).as_vec3() * display_scale(&loaded.model, &profile.0);
            opened.write(ModelOpened { path: path.clone(), size });
            commands.insert_resource(CurrentModel {
                model: loaded.model,
                revision,
                path: path.clone(),
                solid: SharedSolid::default(),
            });
            changed.write(ModelChanged { revision });
        }
        Err(e) => {
            error!("{}: cannot be read: {e}", path.display());
            *status = LoadStatus::Failed { path: path.clone(), message: e.to_string() };
        }
    }
}

/// Moves the model's placement and everything shown in its place when the workspace moves.
fn follow_workspace(
    workspace: Res<Workspace>,
    placement: Option<ResMut<ModelPlacement>>,
    mut shown: Query<&mut Transform, With<InWorkspace>>,
    mut before: Local<Workspace>,
) {
    if *workspace == *before {
        return;
    }
    let delta = workspace.0 * Transform::from_matrix(before.0.to_matrix().inverse());
    if let Some(mut placement) = placement {
        placement.moved(&before, &workspace);
    }
    for mut transform in &mut shown {
        *transform = delta * *transform;
    }
    *before = *workspace;
}

/// From model units to the world at the workspace's origin: at print size, on the floor (y = 0),
/// centred over the origin.
pub fn on_the_floor(model: &Model, profile: &PrintProfile) -> Transform {
    let scale = display_scale(model, profile);
    let (lo, hi) = model.bounds();
    let centre = ((lo + hi) / 2.0).as_vec3();
    Transform::from_translation(Vec3::new(-centre.x, -lo.y as f32, -centre.z) * scale).with_scale(Vec3::splat(scale))
}

/// Shown in the model's place: moves with the workspace.
#[derive(Component, Default)]
pub struct InWorkspace;

/// Metres per model unit when shown: the print's own size, as the balance simulation uses.
pub fn display_scale(model: &Model, profile: &PrintProfile) -> f32 {
    (model.print_scale(profile.target_size_mm) / 1000.0) as f32
}

/// Each triangle's material colour (light grey without one), as the mesh's vertex colours take it.
pub fn own_colours(model: &Model) -> Vec<[f32; 4]> {
    model
        .triangles
        .iter()
        .map(|t| {
            let [r, g, b] =
                t.material.and_then(|m| model.materials.get(m as usize)).map_or([0.75, 0.75, 0.78], |m| m.color);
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
    let model = &current.model;
    let placement = ModelPlacement::new(model, &profile.0, &workspace);
    let transform = placement.transform;
    commands.insert_resource(placement);
    commands.spawn((
        ModelView,
        Mesh3d(meshes.add(build_mesh(model))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::WHITE,
            perceptual_roughness: 0.8,
            double_sided: true,
            cull_mode: None,
            ..default()
        })),
        transform,
        Visibility::default(),
    ));
}
