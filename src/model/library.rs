//! The class's models on disk: those in the class folders (Blocks' save folder, `--models DIR` or
//! the profile's `models_dir`) and in the open model's folder, newest first, rescanned every second
//! in the background; when the open file changes on disk (the child saved again in Blocks) it
//! opens again by itself.

use super::current::CurrentModel;
use super::load::OpenModel;
use crate::schedule::AppSystems;
use bevy::prelude::*;
use bevy::tasks::{IoTaskPool, Task, futures::check_ready};
use printready_core::io::library::{self, find_models};
use std::path::PathBuf;
use std::time::{Duration, SystemTime};

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ClassFolders>()
        .init_resource::<Library>()
        .add_systems(Update, scan_folders.in_set(AppSystems::Input));
}

/// The class folders to list, besides the open model's own.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct ClassFolders(pub Vec<PathBuf>);

/// The models found at the last scan, and the open file as it was then.
#[derive(Resource)]
pub struct Library {
    pub found: library::Library,
    every: Timer,
    /// The scan in progress: folders are read off the main thread, so a slow school share never
    /// holds up a frame.
    scanning: Option<Task<Scan>>,
    scanned: bool,
    open_file: Option<OpenFile>,
}

/// The open model's file and when it was last written.
type OpenFile = (PathBuf, Option<SystemTime>);

struct Scan {
    found: library::Library,
    open_file: Option<OpenFile>,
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
            found: library::Library::default(),
            every: Timer::new(interval, TimerMode::Repeating),
            scanning: None,
            scanned: false,
            open_file: None,
        }
    }
}

fn scan_folders(
    time: Res<Time>,
    folders: Res<ClassFolders>,
    current: Option<Res<CurrentModel>>,
    mut library: ResMut<Library>,
    mut open: MessageWriter<OpenModel>,
) {
    let due = library.every.tick(time.delta()).just_finished() || !library.scanned;
    if let Some(task) = library.scanning.as_mut() {
        let Some(scan) = check_ready(task) else { return };
        library.scanning = None;
        library.found = scan.found;
        if let Some((path, modified)) = &scan.open_file {
            let saved_again = matches!(&library.open_file, Some((was, before)) if was == path && before != modified);
            if saved_again && modified.is_some() {
                info!("{} changed on disk: opening it again", path.display());
                open.write(OpenModel(path.clone()));
            }
        }
        library.open_file = scan.open_file;
    }
    if !due {
        return;
    }
    library.scanned = true;
    let mut dirs = folders.0.clone();
    dirs.extend(current.as_ref().and_then(|c| c.path().parent()).map(|p| p.to_path_buf()));
    let open_path = current.map(|c| c.path().to_path_buf());
    library.scanning = Some(IoTaskPool::get().spawn(async move {
        let open_file = open_path.map(|path| {
            let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
            (path, modified)
        });
        Scan { found: find_models(&dirs), open_file }
    }));
}
