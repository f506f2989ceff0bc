//! Where the model stands in the world: on the workspace's floor, centred over its origin, at
//! print size. The workspace is moved, turned and scaled by the two-hand grab in the headset, and
//! is the identity on a flat screen; whatever is shown in the model's place follows it.

use super::background::{AnalysisThreads, Background};
use super::current::{CurrentModel, ModelChanged};
use crate::schedule::AppSystems;
use bevy::math::DVec3;
use bevy::prelude::*;
use printready_core::mesh::axes::UpAxis;
use printready_core::spatial::bvh::TriangleTree;
use printready_core::{Model, PrintProfile};
use std::sync::Arc;

pub(super) fn plugin(app: &mut App) {
    app.register_type::<Workspace>()
        .register_type::<InWorkspace>()
        .init_resource::<Workspace>()
        .init_resource::<SurfaceIndex>()
        .add_systems(Update, follow_workspace.in_set(AppSystems::Change))
        .add_systems(
            Update,
            (index_surface.run_if(on_message::<ModelChanged>), hand_the_surface_over)
                .chain()
                .in_set(AppSystems::Analyse),
        );
}

/// The model's triangles indexed for picking, built on the async compute pool for each revision
/// (for a million triangles it takes longer than many frames): until it is there the pointer
/// meets nothing.
pub type SurfaceIndex = Background<Arc<TriangleTree>>;

fn index_surface(current: Res<CurrentModel>, threads: Res<AnalysisThreads>, mut index: ResMut<SurfaceIndex>) {
    let model = current.shared();
    index.start(current.revision(), *threads, move || {
        let corners = model.triangles.iter().map(|t| t.vertices.map(|v| model.positions[v as usize])).collect();
        Arc::new(TriangleTree::new(corners, 0.0))
    });
}

/// The index of the current revision, once built, to the placement that shows it.
fn hand_the_surface_over(
    current: Option<Res<CurrentModel>>,
    mut index: ResMut<SurfaceIndex>,
    placement: Option<ResMut<ModelPlacement>>,
) {
    let revision = current.map(|c| c.revision());
    index.finish(revision);
    let (Some(revision), Some(mut placement)) = (revision, placement) else { return };
    if placement.surface.is_none()
        && let Some(surface) = index.current(revision)
    {
        placement.surface = Some(surface.clone());
    }
}

/// The workspace the model stands in.
#[derive(Resource, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Resource)]
pub struct Workspace(pub Transform);

/// Shown in the model's place: moves with the workspace.
#[derive(Component, Reflect, Default)]
#[reflect(Component)]
pub struct InWorkspace;

/// Where the shown model sits in the world (a millimetre of print is a millimetre of world at the
/// workspace's scale 1), with its triangles to pick with a pointer once they are indexed.
#[derive(Resource)]
pub struct ModelPlacement {
    /// Metres of print per model unit.
    pub scale: f32,
    /// From model units to the world: the workspace after the placement on its floor.
    pub transform: Transform,
    /// The triangles to pick, from [`SurfaceIndex`]: none until it is built for this revision.
    pub surface: Option<Arc<TriangleTree>>,
    /// The file's up axis, for the report's points.
    up: UpAxis,
    /// The model's longest side at print size.
    extent_mm: f32,
}

impl ModelPlacement {
    /// The placement of `model`, whose bounds are `bounds`, in `workspace`.
    pub fn new(model: &Model, bounds: (DVec3, DVec3), profile: &PrintProfile, workspace: &Workspace) -> Self {
        let scale = display_scale(model, profile);
        ModelPlacement {
            scale,
            transform: workspace.0 * on_the_floor(model, bounds, profile),
            surface: None,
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
        let hit = self.surface.as_ref()?.ray_hits(self.to_model(ray.origin), direction).into_iter().next()?;
        Some((ray.origin + *ray.direction * hit.distance as f32 * self.world_per_unit(), hit.triangle))
    }

    /// The triangle nearest to a point in the world, within `within` metres.
    pub fn nearest_triangle(&self, world: Vec3, within: f32) -> Option<usize> {
        let within = f64::from(within / self.world_per_unit());
        self.surface.as_ref()?.nearest_where(self.to_model(world), within, |_| true).map(|(t, _)| t)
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
/// centred over the origin; `(lo, hi)` are its bounds.
pub fn on_the_floor(model: &Model, (lo, hi): (DVec3, DVec3), profile: &PrintProfile) -> Transform {
    let scale = display_scale(model, profile);
    let centre = ((lo + hi) / 2.0).as_vec3();
    Transform::from_translation(Vec3::new(-centre.x, -lo.y as f32, -centre.z) * scale).with_scale(Vec3::splat(scale))
}

/// Metres per model unit when shown: the print's own size, as the balance simulation uses.
pub fn display_scale(model: &Model, profile: &PrintProfile) -> f32 {
    (model.print_scale(profile.target_size_mm) / 1000.0) as f32
}
