//! Opening model files: the one named at start, then any [`OpenModel`] asks for, read in the
//! background with its progress while the model in hand stays shown. A file that cannot be read,
//! or is larger than the app works with, is reported and the model in hand kept; a newer request
//! stops the one before, whose model is never shown.

use super::current::{ChangeModel, ModelOpened, NextModel, Profile};
use super::placement::display_scale;
use super::source::SourceFile;
use crate::schedule::AppSystems;
use crate::text::problems::LoadError;
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use printready_core::PrintProfile;
use printready_core::io::import::{ImportOptions, Warning, load_file_bytes, read_file_in_chunks};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

pub(super) fn plugin(app: &mut App) {
    app.add_message::<OpenModel>()
        .init_resource::<LoadStatus>()
        .init_resource::<TriangleLimit>()
        .add_systems(Startup, open_model_source)
        .init_resource::<Loading>()
        .add_systems(Update, (start_loading, finish_loading).chain().in_set(AppSystems::Change));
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

/// Asks to open a model file in place of the current one.
#[derive(Message, Clone, Debug, PartialEq, Eq)]
pub struct OpenModel(pub PathBuf);

/// What the last load said: shown to the user, the model in hand is kept on an error.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub enum LoadStatus {
    #[default]
    Nothing,
    Loaded {
        warnings: Vec<Warning>,
    },
    Failed {
        path: PathBuf,
        error: LoadError,
    },
}

fn open_model_source(source: Option<Res<ModelSource>>, mut open: MessageWriter<OpenModel>) {
    if let Some(source) = source {
        open.write(OpenModel(source.0.clone()));
    }
}

/// How far a load has got: shared with the task that reads, which stops when it is dropped.
#[derive(Debug, Default)]
pub struct LoadProgress {
    read: AtomicU64,
    size: AtomicU64,
    building: AtomicBool,
    dropped: AtomicBool,
}

/// Where a load is, for the panel's progress line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadStage {
    /// Reading the file: the share read so far.
    Reading(f32),
    /// Welding, cleaning and turning the model: the core's import.
    Building,
}

impl LoadProgress {
    pub fn stage(&self) -> LoadStage {
        if self.building.load(Ordering::Relaxed) {
            return LoadStage::Building;
        }
        let (read, size) = (self.read.load(Ordering::Relaxed), self.size.load(Ordering::Relaxed));
        LoadStage::Reading(if size == 0 { 0.0 } else { read as f32 / size as f32 })
    }
}

/// A model read in the background, its file and its size as shown.
struct Opened {
    model: NextModel,
    warnings: Vec<Warning>,
    source: SourceFile,
    size: Vec3,
}

/// The file being opened, if one is: read, welded and hashed on the async compute pool, so the
/// model in hand stays shown and usable until the new one is ready. A newer request drops it.
#[derive(Resource, Default)]
pub struct Loading(Option<(PathBuf, Arc<LoadProgress>, Task<ReadOutcome>)>);

/// What a read in the background gives: the model, or why not; `None` when it was stopped.
type ReadOutcome = Option<Result<Opened, LoadError>>;

impl Loading {
    /// The file being opened and how far it has got.
    pub fn progress(&self) -> Option<(&Path, LoadStage)> {
        self.0.as_ref().map(|(path, progress, _)| (path.as_path(), progress.stage()))
    }

    pub fn busy(&self) -> bool {
        self.0.is_some()
    }

    fn stop(&mut self) {
        if let Some((_, progress, _)) = self.0.take() {
            progress.dropped.store(true, Ordering::Relaxed);
        }
    }
}

/// The file read, and what it was, or why the app does not open it; `None` when a newer request
/// stopped it.
fn read(path: &Path, limit: TriangleLimit, profile: &PrintProfile, progress: &LoadProgress) -> ReadOutcome {
    let went_on = read_file_in_chunks(path, |read, size| {
        progress.size.store(size, Ordering::Relaxed);
        progress.read.store(read, Ordering::Relaxed);
        !progress.dropped.load(Ordering::Relaxed)
    });
    let bytes = match went_on {
        Ok(Some(bytes)) => bytes,
        Ok(None) => return None,
        Err(e) => return Some(Err(e.into())),
    };
    progress.building.store(true, Ordering::Relaxed);
    let opened = load_file_bytes(&bytes, path, &ImportOptions::default()).map_err(LoadError::from).and_then(|loaded| {
        let triangles = loaded.model.triangles.len();
        if triangles > limit.0 {
            return Err(LoadError::TooManyTriangles { triangles, limit: limit.0 });
        }
        let model = NextModel::new(loaded.model);
        let (lo, hi) = model.bounds();
        let size = (hi - lo).as_vec3() * display_scale(model.model(), profile);
        Ok(Opened { model, warnings: loaded.warnings, source: SourceFile::of(path, &bytes), size })
    });
    Some(opened)
}

/// Starts reading the last file asked for, in place of any still being read.
fn start_loading(
    mut requests: MessageReader<OpenModel>,
    mut loading: ResMut<Loading>,
    (profile, limit): (Res<Profile>, Res<TriangleLimit>),
) {
    let Some(OpenModel(path)) = requests.read().last() else { return };
    loading.stop();
    let progress = Arc::new(LoadProgress::default());
    let (task_path, task_progress, profile, limit) = (path.clone(), progress.clone(), profile.0.clone(), *limit);
    let task = AsyncComputeTaskPool::get().spawn(async move { read(&task_path, limit, &profile, &task_progress) });
    loading.0 = Some((path.clone(), progress, task));
}

/// The model read replaces the one in hand; a file that could not be read leaves it as it was.
fn finish_loading(
    mut loading: ResMut<Loading>,
    mut change: ChangeModel,
    mut status: ResMut<LoadStatus>,
    mut opened: MessageWriter<ModelOpened>,
) {
    let Some((path, _, task)) = loading.0.as_mut() else { return };
    let Some(done) = check_ready(task) else { return };
    let path = path.clone();
    loading.0 = None;
    match done {
        Some(Ok(Opened { model, warnings, source, size })) => {
            for w in &warnings {
                warn!("{}: {w}", path.display());
            }
            *status = LoadStatus::Loaded { warnings };
            opened.write(ModelOpened { path: path.clone(), size, source });
            change.replace(model, path);
        }
        Some(Err(error)) => {
            error!("{}: cannot be read: {error}", path.display());
            *status = LoadStatus::Failed { path, error };
        }
        // Stopped for a newer request, which has its own task.
        None => {}
    }
}
