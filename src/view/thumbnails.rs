//! A picture of each model without Blocks' own, for the Models window: rendered off screen (a
//! camera of its own drawing into an image, the model alone on its render layer), one model at a
//! time, and kept in `.printready/thumbnails/` beside it, where the class library finds it.

use crate::model::library::Library;
use crate::model::mesh::{build_mesh, model_material};
use crate::steps::kept::KeepBesideModels;
use crate::view::picture::PictureOnly;
use bevy::camera::RenderTarget;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::io::library::{Entry, rendered_thumbnail};
use std::collections::HashSet;
use std::path::PathBuf;
use std::time::SystemTime;

/// The side of a rendered picture, in pixels.
const RENDERED_PIXELS: u32 = 256;
/// The render layer only the picture's camera, model and light are on.
const STUDIO_LAYER: usize = 7;
/// Frames drawn before the picture is taken: the mesh uploaded, its pipeline ready.
const FRAMES_BEFORE_THE_PICTURE: u32 = 8;
/// The models the app renders pictures of are at most this big: a larger one waits for the class
/// report, which has time for it.
const MOST_TRIANGLES: usize = 300_000;

pub(super) fn plugin(app: &mut App) {
    // Not for the class report's pictures (`--pictures`), which have no panel to show them in,
    // nor where nothing is kept beside the models (the open day's demo).
    app.init_resource::<Studio>().add_systems(
        Update,
        render_missing_pictures
            .run_if(not(resource_exists::<PictureOnly>))
            .run_if(|keep: Res<KeepBesideModels>| keep.0),
    );
}

/// The picture being rendered, and the models tried already (each once a session per save).
#[derive(Resource, Default)]
struct Studio {
    job: Option<Job>,
    tried: HashSet<(PathBuf, SystemTime)>,
}

enum Job {
    /// The model read and its mesh built, in the background.
    Building { picture: PathBuf, task: Task<Option<(Mesh, Framed)>> },
    /// Its scene drawn, the picture taken after some frames.
    Drawing { picture: PathBuf, target: Handle<Image>, scene: Vec<Entity>, frames: u32 },
    /// The picture asked for: the scene goes once it is saved.
    Saving { scene: Vec<Entity> },
}

/// Marks the studio's scene taken.
#[derive(Resource)]
struct PictureSaved;

fn render_missing_pictures(
    mut commands: Commands,
    library: Res<Library>,
    mut studio: ResMut<Studio>,
    saved: Option<Res<PictureSaved>>,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let studio = &mut *studio;
    match studio.job.take() {
        // A new model to picture is looked for when the library is scanned again, not every frame.
        None if !library.is_changed() => {}
        None => {
            let found = &library.found;
            let missing = found
                .models
                .iter()
                .chain(&found.autosaves)
                .find(|e| e.thumbnail.is_none() && !studio.tried.contains(&(e.file.clone(), e.modified)));
            if let Some(entry) = missing {
                studio.tried.insert((entry.file.clone(), entry.modified));
                studio.job = Some(start_building(entry));
            }
        }
        Some(Job::Building { picture, mut task }) => match check_ready(&mut task) {
            None => studio.job = Some(Job::Building { picture, task }),
            Some(None) => {}
            Some(Some((mesh, bounds))) => {
                let target = images.add(Image::new_target_texture(
                    RENDERED_PIXELS,
                    RENDERED_PIXELS,
                    TextureFormat::Rgba8UnormSrgb,
                    None,
                ));
                let model = (meshes.add(mesh), materials.add(model_material()));
                let scene = spawn_scene(&mut commands, target.clone(), model, bounds);
                studio.job = Some(Job::Drawing { picture, target, scene, frames: 0 });
            }
        },
        Some(Job::Drawing { picture, target, scene, frames }) if frames < FRAMES_BEFORE_THE_PICTURE => {
            studio.job = Some(Job::Drawing { picture, target, scene, frames: frames + 1 });
        }
        Some(Job::Drawing { picture, target, scene, .. }) => {
            let folder_made = picture.parent().is_some_and(|folder| std::fs::create_dir_all(folder).is_ok());
            if folder_made {
                commands.spawn(Screenshot::image(target)).observe(save_to_disk(picture)).observe(
                    |_: On<ScreenshotCaptured>, mut commands: Commands| commands.insert_resource(PictureSaved),
                );
                studio.job = Some(Job::Saving { scene });
            } else {
                // A folder printready may not write to keeps no picture: the row stays grey.
                despawn(&mut commands, &scene);
            }
        }
        Some(Job::Saving { scene }) => match saved {
            Some(_) => {
                commands.remove_resource::<PictureSaved>();
                despawn(&mut commands, &scene);
            }
            None => studio.job = Some(Job::Saving { scene }),
        },
    }
}

/// The sphere around a model, which the picture frames.
struct Framed {
    centre: Vec3,
    radius: f32,
}

/// Reads the model and builds its mesh on the compute pool: a model too large, or one that does
/// not read, gets no picture.
fn start_building(entry: &Entry) -> Job {
    let (file, picture) = (entry.file.clone(), rendered_thumbnail(&entry.file));
    let task = AsyncComputeTaskPool::get().spawn(async move {
        let model = load_path(&file, &ImportOptions::default()).ok()?.model;
        if model.triangles.len() > MOST_TRIANGLES {
            return None;
        }
        let (lo, hi) = model.bounds();
        let bounds = Framed { centre: ((lo + hi) / 2.0).as_vec3(), radius: ((hi - lo).length() / 2.0) as f32 };
        Some((build_mesh(&model), bounds))
    });
    Job::Building { picture, task }
}

/// A camera drawing into `target` from the front, a little above and to the side, as Blocks'
/// own pictures show a model; the model filling the picture; a light from over the camera.
fn spawn_scene(
    commands: &mut Commands,
    target: Handle<Image>,
    (mesh, material): (Handle<Mesh>, Handle<StandardMaterial>),
    bounds: Framed,
) -> Vec<Entity> {
    let layer = RenderLayers::layer(STUDIO_LAYER);
    let fov = 30f32.to_radians();
    let distance = bounds.radius.max(f32::EPSILON) / (fov / 2.0).sin() * 1.05;
    let looking = Vec3::new(0.45, 0.35, 1.0).normalize();
    let eye = Transform::from_translation(bounds.centre + looking * distance).looking_at(bounds.centre, Vec3::Y);
    let camera = commands
        .spawn((
            Name::new("thumbnail camera"),
            Camera3d::default(),
            Camera { order: -2, clear_color: ClearColorConfig::Custom(Color::srgb(0.92, 0.93, 0.95)), ..default() },
            Projection::Perspective(PerspectiveProjection { fov, ..default() }),
            RenderTarget::Image(target.into()),
            eye,
            layer.clone(),
        ))
        .id();
    let light = commands
        .spawn((
            Name::new("thumbnail light"),
            DirectionalLight { illuminance: 6_000.0, ..default() },
            Transform::from_translation(looking + Vec3::Y).looking_at(Vec3::ZERO, Vec3::Y),
            layer.clone(),
        ))
        .id();
    let model = commands.spawn((Name::new("thumbnail model"), Mesh3d(mesh), MeshMaterial3d(material), layer)).id();
    vec![camera, light, model]
}

fn despawn(commands: &mut Commands, scene: &[Entity]) {
    for entity in scene {
        commands.entity(*entity).despawn();
    }
}
