//! The screenshot: `printready --screenshot FILE.png [MODEL]` renders the model, waits for the
//! analyses and the suggested fixes to finish and the renderer to compile what draws them, saves
//! one frame and exits, so what a user sees can be checked without a person at the screen. In the
//! demo (`--demo`) the frame is the first balance test's, mid-fall. With more shots queued
//! (`--pictures`, the class report's), each next model is opened at its step once the frame
//! before is saved, and the app exits after the last.

use super::background_work::BackgroundWork;
use super::demo::Demo;
use crate::model::load::OpenModel;
use crate::schedule::AppSystems;
use crate::steps::balance::simulation::{DropWhenWeighed, Fall};
use crate::steps::gate::StartStep;
use crate::steps::step::Step;
use bevy::prelude::*;
use bevy::render::render_resource::PipelineCache;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy::render::{Render, RenderApp, RenderSystems};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Frames to render, once no work is running and no pipeline is being compiled, before the
/// picture is taken. A frame is rendered while the next is made, so by default the third is the
/// first sure to know whether drawing the first waited for a pipeline (a frame takes 0.06 s under
/// software rendering). The class report's pictures draw each frame as it is made, compiling
/// what it needs first ([`crate::view::picture`]), so the second is sure.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct SettleFrames(pub u32);

impl Default for SettleFrames {
    fn default() -> Self {
        SettleFrames(3)
    }
}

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

/// The most frames a picture waits for pipelines to compile (a few dozen at the start under
/// software rendering): one that never compiles leaves its part out of the picture rather than
/// holding every picture back.
const MOST_COMPILING_FRAMES: u32 = 300;

/// Frames rendered since work last ran, and frames a pipeline was compiling, counted afresh for
/// each shot.
#[derive(Resource, Default)]
struct SettledFrames {
    rendered: u32,
    compiling: u32,
}

/// Whether the renderer was compiling a pipeline when it last drew: what needs it (a model's mesh,
/// a mark drawn the first time) is left out of the frame until it is ready.
#[derive(Resource, Clone, Default)]
struct Compiling(Arc<AtomicBool>);

impl Compiling {
    fn now(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

pub(super) fn plugin(app: &mut App) {
    let compiling = Compiling::default();
    app.init_resource::<SettledFrames>()
        .init_resource::<SettleFrames>()
        .insert_resource(compiling.clone())
        .add_systems(Update, take_screenshot.run_if(resource_exists::<ScreenshotRequest>).in_set(AppSystems::Show));
    if let Some(render) = app.get_sub_app_mut(RenderApp) {
        render.insert_resource(compiling).add_systems(Render, note_compiling.in_set(RenderSystems::Cleanup));
    }
}

fn note_compiling(pipelines: Res<PipelineCache>, compiling: Res<Compiling>) {
    compiling.0.store(pipelines.waiting_pipelines().next().is_some(), Ordering::Relaxed);
}

fn take_screenshot(
    mut commands: Commands,
    request: Res<ScreenshotRequest>,
    (running, compiling): (BackgroundWork, Res<Compiling>),
    fall: Option<Res<Fall>>,
    drop_asked: Option<Res<DropWhenWeighed>>,
    demo: Option<Res<Demo>>,
    (settle, mut settled): (Res<SettleFrames>, ResMut<SettledFrames>),
) {
    if demo.is_some() {
        if fall.is_some_and(|f| f.elapsed_s >= MID_FALL_S && f.rest_seconds().is_none()) && settled.rendered == 0 {
            settled.rendered = 1;
            save_screenshot(&mut commands, &request);
        }
        return;
    }
    // Suggestions start once the analyses are in, so a frame between them resets the count.
    // A model let go (`--simulate`) is shown where it comes to rest.
    let falling = drop_asked.is_some() || fall.is_some_and(|f| f.rest_seconds().is_none());
    if compiling.now() {
        settled.compiling += 1;
        if settled.compiling == MOST_COMPILING_FRAMES {
            warn!(
                "a pipeline is still compiling after {MOST_COMPILING_FRAMES} frames: the picture is taken without it"
            );
        }
    }
    let waiting_for_pipelines = compiling.now() && settled.compiling < MOST_COMPILING_FRAMES;
    if running.any() || falling || waiting_for_pipelines {
        settled.rendered = 0;
        return;
    }
    settled.rendered += 1;
    if settled.rendered == settle.0 {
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
            *settled = SettledFrames::default();
        }
        None => {
            exit.write(AppExit::Success);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An app that takes a picture, with whether the renderer is compiling a pipeline.
    fn picture_app(compiling: bool) -> App {
        let mut app = crate::headless_app(None);
        app.add_plugins(plugin).insert_resource(ScreenshotRequest("unsaved.png".into()));
        app.world().resource::<Compiling>().0.store(compiling, Ordering::Relaxed);
        app
    }

    /// The pictures asked for after `frames` more frames.
    fn shots_after(app: &mut App, frames: u32) -> usize {
        (0..frames).for_each(|_| app.update());
        app.world_mut().query::<&Screenshot>().iter(app.world()).count()
    }

    #[test]
    fn the_picture_is_taken_the_third_frame_after_the_last_pipeline_is_compiled() {
        let mut app = picture_app(true);
        assert_eq!(shots_after(&mut app, 10), 0, "nothing taken while a pipeline compiles");
        app.world().resource::<Compiling>().0.store(false, Ordering::Relaxed);
        let settle = SettleFrames::default().0;
        assert_eq!(shots_after(&mut app, settle - 1), 0);
        assert_eq!(shots_after(&mut app, 1), 1);
    }

    #[test]
    fn a_pipeline_that_never_compiles_holds_the_picture_back_only_so_long() {
        let mut app = picture_app(true);
        assert_eq!(shots_after(&mut app, MOST_COMPILING_FRAMES + SettleFrames::default().0 - 2), 0);
        assert_eq!(shots_after(&mut app, 1), 1);
    }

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
