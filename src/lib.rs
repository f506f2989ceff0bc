//! The printready app: [`AppPlugin`] opens a window (and a headset session when there is one) and
//! adds [`FeaturePlugins`], the app's features in layer order, each layer a folder using only
//! those above it:
//!
//! `third_party` -> `text`, `palette`, `schedule` -> `model` -> `input` -> `steps` -> `editing` ->
//! `view` -> `cli`
//!
//! The headless tests and the `frames` timedemo run the same [`FeaturePlugins`] ([`headless_app`]); the core crate does the geometry, these
//! plugins turn its results into entities.

pub mod cli;
pub mod editing;
pub mod input;
#[cfg(test)]
mod layers;
pub mod model;
pub mod palette;
pub mod schedule;
pub mod steps;
pub mod text;
pub mod third_party;
pub mod view;

use bevy::app::PluginGroupBuilder;
use bevy::prelude::*;
use std::path::{Path, PathBuf};

/// The sample model, opened when no model is named: beside the binary (`assets/models/` next to
/// an installed one), else in the source folder it was built from, else the copy built into the
/// binary, written out to the temporary folder.
pub fn sample_model_path() -> PathBuf {
    sample_in(&assets_folders(), &std::env::temp_dir().join("printready-sample"))
}

/// Where printready's assets are, first first: `assets/` beside the binary (an installed one),
/// then in the source folder it was built from.
fn assets_folders() -> Vec<PathBuf> {
    let beside = std::env::current_exe().ok().and_then(|exe| exe.parent().map(|dir| dir.join("assets")));
    beside.into_iter().chain([PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/assets"))]).collect()
}

/// The assets folder Bevy's asset server reads the headset's room from: the first of
/// [`assets_folders`] that has it (else the first, and the room says it is missing).
pub fn assets_folder() -> PathBuf {
    let folders = assets_folders();
    let found = folders.iter().find(|folder| folder.join(model::room::ROOM_SCENE).is_file());
    found.unwrap_or(&folders[0]).clone()
}

/// Bevy's asset server on `folder`, watching it for changes when `watch` is set.
pub fn assets_in(folder: &Path, watch: bool) -> AssetPlugin {
    AssetPlugin {
        file_path: folder.to_string_lossy().into_owned(),
        watch_for_changes_override: Some(watch),
        ..default()
    }
}

/// The sample in the first of `assets` folders that has it, or the built-in copy written to
/// `fallback` (a folder printready may write in).
fn sample_in(assets: &[PathBuf], fallback: &Path) -> PathBuf {
    const MODEL: (&str, &[u8]) = ("seesaw.obj", include_bytes!("../assets/models/seesaw.obj"));
    const MATERIALS: (&str, &[u8]) = ("seesaw.mtl", include_bytes!("../assets/models/seesaw.mtl"));
    if let Some(found) = assets.iter().map(|dir| dir.join("models").join(MODEL.0)).find(|p| p.is_file()) {
        return found;
    }
    for (name, bytes) in [MODEL, MATERIALS] {
        let file = fallback.join(name);
        if std::fs::read(&file).ok().as_deref() != Some(bytes) {
            // A folder that cannot be written leaves the path to a file that is not there: the app
            // then says it cannot be read, as for any other missing model.
            let _ = std::fs::create_dir_all(fallback).and_then(|()| std::fs::write(&file, bytes));
        }
    }
    fallback.join(MODEL.0)
}

/// Every feature of the app that runs without a window: the model, the input devices, the steps
/// with their analyses, the editing, and the views that need no renderer. The app adds them all,
/// and so do the headless tests, so a feature added here is tested as users run it.
pub struct FeaturePlugins;

impl PluginGroup for FeaturePlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(schedule::plugin)
            .add(model::plugin)
            .add(input::plugin)
            .add(steps::plugin)
            .add(editing::plugin)
            .add(view::plugin)
    }
}

/// The app without a window or a renderer, on `source` when given: what the headless tests and
/// the `frames` timedemo run, the same [`FeaturePlugins`] as the app. Its assets are the app's,
/// not watched for changes.
pub fn headless_app(source: Option<PathBuf>) -> App {
    headless_app_with(source, assets_in(&assets_folder(), false))
}

/// The same, its assets read by `assets` (another folder, watched, say).
pub fn headless_app_with(source: Option<PathBuf>, assets: AssetPlugin) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.set(model::background::task_pools()),
        assets,
        TransformPlugin,
        bevy::world_serialization::WorldSerializationPlugin,
    ))
    .init_asset::<Mesh>()
    .init_asset::<StandardMaterial>();
    if let Some(source) = source {
        app.insert_resource(model::load::ModelSource(source));
    }
    app.add_plugins(FeaturePlugins);
    app
}

/// The window's size for `--picture`, in pixels.
const PICTURE_SIZE: (u32, u32) = (480, 360);

/// The whole app, in a window and, with `headset`, in a headset session.
pub struct AppPlugin {
    pub model: PathBuf,
    /// Save one frame to this file and exit (`--screenshot`).
    pub screenshot: Option<PathBuf>,
    /// With a screenshot: the shots to take after it in the same launch, each of another model
    /// at its step (`--pictures`, the class report's).
    pub next_shots: Vec<view::screenshot::Shot>,
    /// The step to open at (`--step`), so a screenshot can show any step's view.
    pub step: steps::step::Step,
    /// Drop the model in the balance test as soon as it is weighed (`--simulate`).
    pub simulate: bool,
    /// The model alone in a small window, no panels (`--picture`): the class report's pictures.
    pub picture: bool,
    pub profile: printready_core::PrintProfile,
    /// The class folders the Models window lists.
    pub class_folders: Vec<PathBuf>,
    /// The Models window open at the start: the app was started without a model, so the one to
    /// check is still to be picked.
    pub models_window_open: bool,
    pub language: text::lang::Language,
    /// Start a headset session (an OpenXR runtime is there): bevy_mod_openxr's plugins.
    pub headset: bool,
    /// The headset's scene on the desktop, seen from a simulated head, its hands driven by the
    /// keyboard and the mouse (`--simulator`).
    pub simulator: bool,
    /// Open the simulator's world inspector at the start (`--inspector`).
    pub inspector: bool,
    /// The open day's demo of these models (`--demo`); the first is `model`.
    pub demo: Option<Vec<PathBuf>>,
    /// Record the head and hands of every frame to this file (`--record`).
    pub record: Option<PathBuf>,
    /// Play these frames back into the head and hands (`--replay`).
    pub replay: Option<Vec<input::recording::Frame>>,
}

impl Plugin for AppPlugin {
    fn build(&self, app: &mut App) {
        // The assets are watched: the room's scene file is read again when it is saved.
        let window = DefaultPlugins.set(model::background::task_pools()).set(assets_in(&assets_folder(), true)).set(
            WindowPlugin {
                primary_window: Some(Window {
                    title: "printready".into(),
                    resolution: if self.picture { PICTURE_SIZE.into() } else { default() },
                    ..default()
                }),
                ..default()
            },
        );
        // No one watches the class report's pictures being drawn: each frame is drawn as it is
        // made, waiting for what it needs compiled, so a picture settles in fewer frames.
        let window = if self.picture {
            window
                .set(bevy::render::RenderPlugin { synchronous_pipeline_compilation: true, ..default() })
                .disable::<bevy::render::pipelined_rendering::PipelinedRenderingPlugin>()
        } else {
            window
        };
        if self.headset {
            app.add_plugins(third_party::openxr::with_headset(window));
            // After bevy_mod_openxr's plugins: they make the schedule the bindings are suggested in.
            app.add_plugins(input::headset::plugin);
        } else {
            app.add_plugins(window);
        }
        app.insert_resource(ClearColor(palette::BACKGROUND))
            .insert_resource(model::load::ModelSource(self.model.clone()))
            .insert_resource(model::current::Profile(self.profile.clone()))
            .insert_resource(model::library::ClassFolders(self.class_folders.clone()))
            .insert_resource(view::panel::ModelsWindowOpen(self.models_window_open))
            .insert_resource(text::lang::Texts::of(self.language))
            .add_plugins((FeaturePlugins, view::window_plugin))
            .insert_resource(self.step);
        if self.simulator {
            app.add_plugins((input::simulator::plugin, view::simulator::plugin, view::inspector::plugin));
        }
        if self.inspector {
            app.insert_resource(view::inspector::InspectorOpen);
        }
        if let Some(models) = &self.demo {
            app.add_plugins(view::demo::plugin).insert_resource(view::demo::Demo::new(models.clone()));
        }
        if let Some(path) = &self.record {
            match input::recording::Recorder::create(path) {
                Ok(recorder) => {
                    app.insert_resource(recorder);
                }
                Err(e) => error!("{}: the recording cannot be written: {e}", path.display()),
            }
        }
        if let Some(frames) = &self.replay {
            app.insert_resource(input::recording::Replay::new(frames.clone()));
        }
        if self.headset || self.simulator {
            // The world panel after the panels' egui setup, which it overrides.
            app.add_plugins((model::room::plugin, view::room::plugin, view::world_panel::plugin));
        }
        if self.picture {
            picture_only(app);
        }
        if self.simulate {
            app.insert_resource(steps::balance::simulation::DropWhenWeighed);
        }
        if let Some(path) = &self.screenshot {
            app.insert_resource(view::screenshot::ScreenshotRequest(path.clone()))
                .insert_resource(view::screenshot::NextShots(self.next_shots.iter().cloned().collect()));
        }
    }
}

/// The class report's picture (`--picture`): the model alone, drawn once it is analysed, no fixes
/// worked out, only the analysis of the step shown, and that on every core, as no one is at the
/// window to see a frame stutter.
fn picture_only(app: &mut App) {
    app.add_plugins(view::picture::plugin)
        .insert_resource(steps::suggestions::NoSuggestions)
        .insert_resource(steps::step::OnlyTheStepShown)
        .insert_resource(model::background::AnalysisThreads(printready_core::parallel::cores()));
}

/// Opens the window and runs until it is closed (or the screenshot is saved); the exit status.
pub fn run_app(app: AppPlugin) -> u8 {
    exit_status(App::new().add_plugins(app).run())
}

/// The process's exit status for how an app ended.
pub fn exit_status(exit: AppExit) -> u8 {
    match exit {
        AppExit::Success => 0,
        AppExit::Error(code) => code.get(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_picture_is_analysed_on_every_core() {
        let mut app = App::new();
        app.init_resource::<model::background::AnalysisThreads>();
        assert_eq!(
            app.world().resource::<model::background::AnalysisThreads>().0,
            printready_core::parallel::cores().saturating_sub(1).max(1)
        );
        picture_only(&mut app);
        assert_eq!(app.world().resource::<model::background::AnalysisThreads>().0, printready_core::parallel::cores());
    }

    #[test]
    fn the_sample_is_found_beside_the_binary_or_written_from_the_built_in_copy() {
        let bundled = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/assets"));
        let nowhere = PathBuf::from("/no/such/folder");
        let temporary = tempfile::tempdir().unwrap();
        assert_eq!(sample_in(&[nowhere.clone(), bundled.clone()], temporary.path()), bundled.join("models/seesaw.obj"));
        // Neither beside the binary nor in a source folder: the copy built in, materials too.
        let written = sample_in(&[nowhere], temporary.path());
        assert_eq!(written, temporary.path().join("seesaw.obj"));
        let loaded = printready_core::io::import::load_path(&written, &Default::default()).unwrap();
        assert_eq!(loaded.model.triangles.len(), 24);
        assert!(loaded.warnings.is_empty(), "the materials are there: {:?}", loaded.warnings);
    }
}
