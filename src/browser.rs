//! The browser plugin: the models in the class's folder (Blocks' save folder, `--models DIR` or the
//! profile's `models_dir`) and in the open model's folder, newest first, rescanned every second;
//! when the open file changes on disk (the child saved again in Blocks) it opens again by itself.

use crate::model::{AppSystems, CurrentModel, OpenModel};
use bevy::prelude::*;
use printready_core::library::{ModelFile, find_models};
use std::path::PathBuf;
use std::time::{Duration, SystemTime};

pub fn plugin(app: &mut App) {
    app.init_resource::<ModelFolders>()
        .init_resource::<Library>()
        .add_systems(Update, scan_folders.in_set(AppSystems::Input));
}

/// The class's folders to list, besides the open model's own.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct ModelFolders(pub Vec<PathBuf>);

/// The models found at the last scan, and the open file as it was then.
#[derive(Resource)]
pub struct Library {
    pub files: Vec<ModelFile>,
    every: Timer,
    scanned: bool,
    open_file: Option<(PathBuf, Option<SystemTime>)>,
}

impl Default for Library {
    fn default() -> Self {
        Library::every(Duration::from_secs(1))
    }
}

impl Library {
    /// A library rescanned at this interval.
    pub fn every(interval: Duration) -> Self {
        Library {
            files: Vec::new(),
            every: Timer::new(interval, TimerMode::Repeating),
            scanned: false,
            open_file: None,
        }
    }
}

fn scan_folders(
    time: Res<Time>,
    folders: Res<ModelFolders>,
    current: Option<Res<CurrentModel>>,
    mut library: ResMut<Library>,
    mut open: MessageWriter<OpenModel>,
) {
    if !library.every.tick(time.delta()).just_finished() && library.scanned {
        return;
    }
    library.scanned = true;
    let mut dirs = folders.0.clone();
    dirs.extend(current.as_ref().and_then(|c| c.path.parent()).map(|p| p.to_path_buf()));
    library.files = find_models(&dirs);

    let Some(current) = current else { return };
    let modified = std::fs::metadata(&current.path).and_then(|m| m.modified()).ok();
    let saved_again =
        matches!(&library.open_file, Some((path, before)) if *path == current.path && *before != modified);
    if saved_again && modified.is_some() {
        info!("{} changed on disk: opening it again", current.path.display());
        open.write(OpenModel(current.path.clone()));
    }
    library.open_file = Some((current.path.clone(), modified));
}
