//! The printready app: one [`AppPlugin`] that adds one plugin per feature.
//!
//! Each feature module exposes `plugin(app)`; the core crate does the geometry, these plugins
//! turn its results into entities.

pub mod analysis;
pub mod autosave;
pub mod balance;
pub mod balance_sim;
pub mod browser;
mod camera;
pub mod class_report;
pub mod cli;
pub mod connectedness;
pub mod controllers;
pub mod cross_section;
pub mod doctor;
pub mod export;
pub mod grab;
pub mod history;
pub mod lang;
pub mod model;
mod screenshot;
pub mod stepper;
pub mod strength;
pub mod suggestions;
mod third_party;
pub mod tools;
pub mod ui;
pub mod words;
pub mod world_panel;
pub mod xr;

use bevy::prelude::*;
use std::path::PathBuf;
use std::process::ExitCode;

/// The bundled sample model, opened when no model is named.
pub fn sample_model_path() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models/seesaw.obj"))
}

/// The display the app's window opens on, or why there is none (winit would panic without one).
pub fn window_display() -> Result<String, String> {
    if !cfg!(target_os = "linux") {
        return Ok("the desktop".to_owned());
    }
    let named = |key: &str| std::env::var(key).ok().filter(|v| !v.is_empty());
    match (named("WAYLAND_DISPLAY"), named("DISPLAY")) {
        (Some(wayland), _) => Ok(format!("Wayland display {wayland}")),
        (None, Some(x)) => Ok(format!("X display {x}")),
        (None, None) => Err("no display to open a window on: neither DISPLAY nor WAYLAND_DISPLAY is set".to_owned()),
    }
}

/// The window's size for `--picture`, in pixels.
const PICTURE_SIZE: (u32, u32) = (480, 360);

/// The whole app on a flat screen.
pub struct AppPlugin {
    pub model: PathBuf,
    /// Save one frame to this file and exit (`--screenshot`).
    pub screenshot: Option<PathBuf>,
    /// The step to open at (`--step`), so a screenshot can show any step's view.
    pub step: stepper::Step,
    /// Drop the model in the balance test as soon as it is weighed (`--simulate`).
    pub simulate: bool,
    /// The model alone in a small window, no panels (`--picture`): the class report's pictures.
    pub picture: bool,
    pub profile: printready_core::PrintProfile,
    /// The class's folders the browser lists.
    pub model_folders: Vec<PathBuf>,
    pub language: lang::Language,
    /// Start a headset session (an OpenXR runtime is there): bevy_mod_openxr's plugins.
    pub headset: bool,
}

impl Plugin for AppPlugin {
    fn build(&self, app: &mut App) {
        // The analyses leave one core to the main thread, which draws the frames.
        printready_core::parallel::set_max_threads(printready_core::parallel::cores().saturating_sub(1).max(1));
        let plugins = DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "printready".into(),
                resolution: if self.picture { PICTURE_SIZE.into() } else { default() },
                ..default()
            }),
            ..default()
        });
        let plugins = if self.headset { bevy_mod_openxr::add_xr_plugins(plugins) } else { plugins };
        app.add_plugins(plugins);
        if self.headset {
            // After bevy_mod_openxr's plugins: they make the schedule the bindings are suggested in.
            app.add_plugins(xr::plugin);
        }
        app.insert_resource(ClearColor(Color::srgb(0.16, 0.17, 0.20)))
            .insert_resource(model::ModelSource(self.model.clone()))
            .insert_resource(model::Profile(self.profile.clone()))
            .insert_resource(browser::ModelFolders(self.model_folders.clone()))
            .insert_resource(lang::Texts::of(self.language))
            // The model and what is worked out from it, then what the user works it with.
            .add_plugins((
                model::plugin,
                connectedness::plugin,
                balance::plugin,
                balance_sim::plugin,
                strength::plugin,
                suggestions::plugin,
                history::plugin,
                autosave::plugin,
                stepper::plugin,
                export::plugin,
                browser::plugin,
                cross_section::plugin,
            ))
            .add_plugins((
                controllers::plugin,
                grab::plugin,
                tools::plugin,
                camera::plugin,
                ui::plugin,
                screenshot::plugin,
            ));
        if self.headset {
            app.add_plugins(world_panel::plugin);
        }
        app.insert_resource(self.step);
        if self.picture {
            app.insert_resource(ui::PictureOnly);
        }
        if self.simulate {
            app.insert_resource(balance_sim::DropWhenWeighed);
        }
        if let Some(path) = &self.screenshot {
            app.insert_resource(screenshot::ScreenshotRequest(path.clone()));
        }
    }
}

/// Opens the window and runs until it is closed (or the screenshot is saved).
pub fn run_app(app: AppPlugin) -> ExitCode {
    match App::new().add_plugins(app).run() {
        AppExit::Success => ExitCode::SUCCESS,
        AppExit::Error(code) => ExitCode::from(code.get()),
    }
}
