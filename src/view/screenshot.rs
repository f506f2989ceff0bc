//! The screenshot: `printready --screenshot FILE.png [MODEL]` renders the model, waits for
//! the analyses and the suggested fixes to finish, saves one frame and exits, so what a user sees can be checked without a
//! person at the screen. In the demo (`--demo`) the frame is the first balance test's, mid-fall.
//! With more shots queued (`--pictures`, the class report's), each next model is opened at its
//! step once the frame before is saved, and the app exits after the last.

use super::background_work::BackgroundWork;
use super::demo::Demo;
use crate::model::load::OpenModel;
use crate::schedule::AppSystems;
use crate::steps::balance::simulation::{DropWhenWeighed, Fall};
use crate::steps::gate::StartStep;
use crate::steps::step::Step;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use std::collections::VecDeque;
use std::path::PathBuf;

/// Frames to render, once no analysis is running, before the picture is taken: the window, meshes
/// and shadows settle first.
const SETTLE_FRAMES: u32 = 20;

/// The same for each next shot in the launch: the window has settled, only the new model's mesh
/// and shadows are drawn afresh (a frame takes 0.1 s under software rendering).
const NEXT_SETTLE_FRAMES: u32 = 5;

/// How long the demo's model has been let go when its picture is taken: in the air or toppling.
const MID_FALL_S: f32 = 0.4;

/// Where to save the screenshot; the plugin does nothing without it.
#[derive(Resource, Clone, Debug)]
pub struct ScreenshotRequest(pub PathBuf);

/// A picture of a model at a step, saved to a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Shot {
    pub model: PathBuf,
    pub step: Step,
    pub file: PathBuf,
}

impl Shot {
    /// The shot as a line of a `--pictures` list: the step's key, the picture's file and the
    /// model, tab-separated.
    pub fn line(&self) -> String {
        format!("{}\t{}\t{}\n", self.step.key(), self.file.display(), self.model.display())
    }

    /// The shots of a `--pictures` list, one a line (see [`Shot::line`]); a line that is not one is
    /// an error naming it.
    pub fn list(text: &str) -> Result<Vec<Shot>, String> {
        let shots: Vec<Shot> = text
            .lines()
            .enumerate()
            .filter(|(_, line)| !line.trim().is_empty())
            .map(|(n, line)| match line.splitn(3, '\t').collect::<Vec<_>>()[..] {
                [step, file, model] => Ok(Shot {
                    step: step.parse().map_err(|e| format!("line {}: {e}", n + 1))?,
                    file: file.into(),
                    model: model.into(),
                }),
                _ => Err(format!("line {}: not a step, a picture's file and a model, tab-separated", n + 1)),
            })
            .collect::<Result<_, _>>()?;
        if shots.is_empty() {
            return Err("no pictures in the list".to_owned());
        }
        Ok(shots)
    }
}

/// The shots to take after the one asked for, in order, in the same launch.
#[derive(Resource, Clone, Debug, Default)]
pub struct NextShots(pub VecDeque<Shot>);

/// Frames rendered since the analyses last ran, counted afresh for each shot, and how many the
/// shot waits for.
#[derive(Resource)]
struct SettledFrames {
    rendered: u32,
    needed: u32,
}

impl Default for SettledFrames {
    fn default() -> Self {
        SettledFrames { rendered: 0, needed: SETTLE_FRAMES }
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<SettledFrames>()
        .add_systems(Update, take_screenshot.run_if(resource_exists::<ScreenshotRequest>).in_set(AppSystems::Show));
}

fn take_screenshot(
    mut commands: Commands,
    request: Res<ScreenshotRequest>,
    running: BackgroundWork,
    fall: Option<Res<Fall>>,
    drop_asked: Option<Res<DropWhenWeighed>>,
    demo: Option<Res<Demo>>,
    mut settled: ResMut<SettledFrames>,
) {
    let needed = settled.needed;
    let frames = &mut settled.rendered;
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
    if *frames == needed {
        save_screenshot(&mut commands, &request);
    }
}

/// Saves the next frame to the file asked for, then opens the next shot's model, or exits after
/// the last.
fn save_screenshot(commands: &mut Commands, request: &ScreenshotRequest) {
    commands.spawn(Screenshot::primary_window()).observe(save_to_disk(request.0.clone())).observe(next_shot);
}

fn next_shot(
    _: On<ScreenshotCaptured>,
    mut commands: Commands,
    next: Option<ResMut<NextShots>>,
    mut settled: ResMut<SettledFrames>,
    mut open: MessageWriter<OpenModel>,
    mut exit: MessageWriter<AppExit>,
) {
    match next.and_then(|mut next| next.0.pop_front()) {
        Some(shot) => {
            commands.insert_resource(ScreenshotRequest(shot.file));
            // At its step as the first model was: the gate starts another file there, the same
            // file again keeps the step it is given.
            commands.insert_resource(shot.step);
            commands.insert_resource(StartStep(shot.step));
            open.write(OpenModel(shot.model));
            *settled = SettledFrames { rendered: 0, needed: NEXT_SETTLE_FRAMES };
        }
        None => {
            exit.write(AppExit::Success);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_of_shots_reads_back_what_was_written() {
        let shots = vec![
            Shot { model: "class/ann/model.obj".into(), step: Step::Balance, file: "/tmp/1.png".into() },
            Shot { model: "class/bo b/robot.obj".into(), step: Step::Import, file: "/tmp/2.png".into() },
        ];
        let text: String = shots.iter().map(Shot::line).collect();
        assert_eq!(Shot::list(&text), Ok(shots));
    }

    #[test]
    fn a_broken_list_is_an_error_naming_its_line() {
        assert_eq!(Shot::list(""), Err("no pictures in the list".to_owned()));
        let error = Shot::list("balance\t/tmp/1.png\tmodel.obj\nmodel.obj\n").unwrap_err();
        assert!(error.starts_with("line 2: not a step"), "{error}");
        assert!(Shot::list("sideways\t/tmp/1.png\tmodel.obj").unwrap_err().starts_with("line 1: no step 'sideways'"));
    }
}
