//! Opening model files: the one named at start, then any [`OpenModel`] asks for. A file that
//! cannot be read, or is larger than the app works with, is reported and the model in hand kept.

use super::current::{ChangeModel, ModelOpened, Profile};
use super::placement::display_scale;
use super::source::SourceFile;
use crate::schedule::AppSystems;
use crate::text::problems::LoadError;
use bevy::prelude::*;
use printready_core::io::import::{ImportOptions, Loaded, load_file_bytes, read_file};
use std::path::{Path, PathBuf};

pub(super) fn plugin(app: &mut App) {
    app.add_message::<OpenModel>()
        .init_resource::<LoadStatus>()
        .init_resource::<TriangleLimit>()
        .add_systems(Startup, open_model_source)
        .add_systems(Update, open_models.in_set(AppSystems::Change));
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
        warnings: Vec<String>,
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

/// The file read, and what it was, or why the app does not open it.
fn read(path: &Path, limit: TriangleLimit) -> Result<(Loaded, SourceFile), LoadError> {
    let bytes = read_file(path)?;
    let loaded = load_file_bytes(&bytes, path, &ImportOptions::default())?;
    let triangles = loaded.model.triangles.len();
    if triangles > limit.0 {
        return Err(LoadError::TooManyTriangles { triangles, limit: limit.0 });
    }
    Ok((loaded, SourceFile::of(path, &bytes)))
}

fn open_models(
    mut requests: MessageReader<OpenModel>,
    mut change: ChangeModel,
    mut status: ResMut<LoadStatus>,
    (profile, limit): (Res<Profile>, Res<TriangleLimit>),
    mut opened: MessageWriter<ModelOpened>,
) {
    let Some(OpenModel(path)) = requests.read().last() else { return };
    match read(path, *limit) {
        Ok((loaded, source)) => {
            for w in &loaded.warnings {
                warn!("{}: {w}", path.display());
            }
            *status = LoadStatus::Loaded { warnings: loaded.warnings };
            let (lo, hi) = loaded.model.bounds();
            let size = (hi - lo).as_vec3() * display_scale(&loaded.model, &profile.0);
            opened.write(ModelOpened { path: path.clone(), size, source });
            change.replace(loaded.model, path.clone());
        }
        Err(error) => {
            error!("{}: cannot be read: {error}", path.display());
            *status = LoadStatus::Failed { path: path.clone(), error };
        }
    }
}
