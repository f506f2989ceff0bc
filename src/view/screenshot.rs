//! The screenshot: `printready --screenshot FILE.png [MODEL]` renders the model, waits for
//! the analyses and the suggested fixes to finish, saves one frame and exits, so what a user sees can be checked without a
//! person at the screen.

use super::background_work::BackgroundWork;
use crate::schedule::AppSystems;
use crate::steps::balance::simulation::{DropWhenWeighed, Fall};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use std::path::PathBuf;

/// Frames to render, once no analysis is running, before the picture is taken: the window, meshes
/// and shadows settle first.
const SETTLE_FRAMES: u32 = 20;

/// Where to save the screenshot; the plugin does nothing without it.
#[derive(Resource, Clone, Debug)]
pub struct ScreenshotRequest(pub PathBuf);

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, take_screenshot.run_if(resource_exists::<ScreenshotRequest>).in_set(AppSystems::Show));
}

fn take_screenshot(
    mut commands: Commands,
    request: Res<ScreenshotRequest>,
    running: BackgroundWork,
    fall: Option<Res<Fall>>,
    drop_asked: Option<Res<DropWhenWeighed>>,
    mut frames: Local<u32>,
) {
    // Suggestions start once the analyses are in, so a frame between them resets the count.
    // A model let go (`--simulate`) is shown where it comes to rest.
    let falling = drop_asked.is_some() || fall.is_some_and(|f| f.rest_seconds().is_none());
    if running.any() || falling {
        *frames = 0;
        return;
    }
    *frames += 1;
    if *frames != SETTLE_FRAMES {
        return;
    }
    commands.spawn(Screenshot::primary_window()).observe(save_to_disk(request.0.clone())).observe(
        |_: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
            exit.write(AppExit::Success);
        },
    );
}
