//! The screenshot: `printready --screenshot FILE.png [MODEL]` renders the model, waits for
//! the analyses and the suggested fixes to finish, saves one frame and exits, so what a user sees can be checked without a
//! person at the screen. In the demo (`--demo`) the frame is the first balance test's, mid-fall.

use super::background_work::BackgroundWork;
use super::demo::Demo;
use crate::schedule::AppSystems;
use crate::steps::balance::simulation::{DropWhenWeighed, Fall};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use std::path::PathBuf;

/// Frames to render, once no analysis is running, before the picture is taken: the window, meshes
/// and shadows settle first.
const SETTLE_FRAMES: u32 = 20;

/// How long the demo's model has been let go when its picture is taken: in the air or toppling.
const MID_FALL_S: f32 = 0.4;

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
    demo: Option<Res<Demo>>,
    mut frames: Local<u32>,
) {
    if demo.is_some() {
        if fall.is_some_and(|f| f.elapsed_s >= MID_FALL_S && f.rest_seconds().is_none()) && *frames == 0 {
            *frames = 1;
            save_screenshot(&mut commands, &request);
        }
        return;
    }
    // Suggestions start once the analyses are in, so a frame between them resets the count.
    // A model let go (`--simulate`) is shown where it comes to rest.
    let falling = drop_asked.is_some() || fall.is_some_and(|f| f.rest_seconds().is_none());
    if running.any() || falling {
        *frames = 0;
        return;
    }
    *frames += 1;
    if *frames == SETTLE_FRAMES {
        save_screenshot(&mut commands, &request);
    }
}

/// Saves the next frame to the file asked for, then exits.
fn save_screenshot(commands: &mut Commands, request: &ScreenshotRequest) {
    commands.spawn(Screenshot::primary_window()).observe(save_to_disk(request.0.clone())).observe(
        |_: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
            exit.write(AppExit::Success);
        },
    );
}
