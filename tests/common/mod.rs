//! What the headless app tests share: the app as users run it, without a window (the same
//! `FeaturePlugins` the app adds), the bundled models, and waiting for the background analyses.

// Each test binary uses only some of these.
#![allow(dead_code)]

use bevy::prelude::*;
use printready::editing::autosave::Finding;
use printready::editing::history::{Edit, Editing};
use printready::model::current::CurrentModel;
use printready::model::library::Library;
use printready::model::load::Loading;
use printready::model::mesh::ModelView;
use printready::model::placement::ModelPlacement;
use printready::view::background_work::BackgroundWork;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The folder a test's copy of a model lives in, kept as long as the app: the app saves its
/// autosave beside the model it opens, never into `assets/` or the corpus.
#[derive(Resource)]
pub struct WorkingCopy(pub tempfile::TempDir);

/// The app without a window: what every plugin test starts from. A model outside the test's own
/// temporary folders (a bundled one, the corpus's) is opened from a copy.
pub fn create_app(source: PathBuf) -> App {
    create_app_with(source, printready::assets_in(&printready::assets_folder(), false))
}

/// The same, its assets read by `assets` (another folder, watched, say).
pub fn create_app_with(source: PathBuf, assets: AssetPlugin) -> App {
    let copy = copy_of(&source);
    let mut app = printready::headless_app_with(Some(copy.as_ref().map_or(source, |(_, to)| to.clone())), assets);
    if let Some((copy, _)) = copy {
        app.insert_resource(copy);
    }
    app.insert_resource(Library::every(Duration::from_millis(1)));
    app
}

/// A working copy of a model outside the test's own temporary folders, and the copy's path.
fn copy_of(source: &Path) -> Option<(WorkingCopy, PathBuf)> {
    (source.is_file() && !source.starts_with(std::env::temp_dir())).then(|| {
        let copy = WorkingCopy(tempfile::tempdir().unwrap());
        let to = copy_model(source, &copy.0.path().join(source.file_name().unwrap()));
        (copy, to)
    })
}

fn bundled() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models")
}

pub fn asset(name: &str) -> PathBuf {
    bundled().join(name)
}

/// Copies a model file to `to`, and its material file, if it has one, beside it; the copy's path.
pub fn copy_model(model: &Path, to: &Path) -> PathBuf {
    std::fs::copy(model, to).unwrap();
    let mtl = model.with_extension("mtl");
    if mtl.exists() {
        std::fs::copy(&mtl, to.with_extension("mtl")).unwrap();
    }
    to.to_path_buf()
}

/// Updates until the model asked for is open, or refused, shown, its surface can be pointed at and
/// its autosave looked for: the app reads, draws, indexes and looks in the background.
pub fn run_until_loaded(app: &mut App) {
    for _ in 0..2000 {
        app.update();
        let world = app.world_mut();
        let revision = world.get_resource::<CurrentModel>().map(CurrentModel::revision);
        let pointable = world.get_resource::<ModelPlacement>().is_some_and(|p| p.surface.is_some());
        let shown = world.query::<&ModelView>().iter(world).any(|view| Some(view.revision) == revision);
        let looked = !world.resource::<Finding>().busy();
        if !world.resource::<Loading>().busy() && looked && (revision.is_none() || (pointable && shown)) {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the model did not open in 10 s");
}

/// Updates until the edits asked for are made: the app makes them in the background.
pub fn run_until_edited(app: &mut App) {
    for _ in 0..2000 {
        app.update();
        if !app.world().resource::<Editing>().busy() {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the edits were not made in 10 s");
}

/// Asks for `edit` and updates until it is made.
pub fn make_edit(app: &mut App, edit: Edit) {
    app.world_mut().write_message(edit);
    run_until_edited(app);
}

/// Updates until the model asked for is open and the analyses running in the background have finished, and one more frame has
/// started none (suggestions start once the three analyses are in); at most 20 s.
pub fn run_until_idle(app: &mut App) {
    run_until_idle_within(app, 20);
}

pub fn run_until_idle_within(app: &mut App, seconds: u64) {
    let mut idle_frames = 0;
    for _ in 0..seconds * 100 {
        app.update();
        let busy = app.world_mut().run_system_cached(|running: BackgroundWork| running.any()).unwrap();
        idle_frames = if busy { 0 } else { idle_frames + 1 };
        if idle_frames == 2 {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("the analysis did not finish");
}

/// A point on the model's surface in the world: the centre of the first triangle of `part`.
pub fn on_part(app: &App, part: &str) -> Vec3 {
    let model = app.world().resource::<CurrentModel>().model();
    let t = model.triangles.iter().find(|t| model.parts[t.part as usize] == part).expect("the part");
    let centre = t.vertices.iter().map(|&v| model.positions[v as usize]).sum::<bevy::math::DVec3>() / 3.0;
    app.world().resource::<ModelPlacement>().to_world(centre)
}
