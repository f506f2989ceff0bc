//! The whole app in a real OpenXR session: run under `../shared/tools/run-with-monado.sh` (Monado's
//! simulated headset and two simulated controllers), as `.ci/run` does. Without a runtime it says
//! so and passes, so a plain `cargo test` needs no headset.
//!
//! The session must reach FOCUSED, hand frames to the runtime, and put the simulated controllers'
//! poses on their `Controller` entities. The simulated controllers press nothing, so the test then
//! drives the right hand's `Controller` as the tools see it: it clicks a step on the panel in the
//! world, draws a strut, takes it back with the stick, grabs the workspace with both hands, lets
//! the model go in the balance test, and opens a 70,000-triangle model, saying how many frames
//! were submitted while it opened and was analysed and the longest gap between two.
//!
//! The session is recorded (`--record`); once it is over, the recording is replayed into the
//! simulator, headless, on another copy of the sample, and must leave the same model, history and
//! workspace as the session did before the balance test.

mod common;

use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use printready::AppPlugin;
use printready::editing::history::Corrections;
use printready::editing::tools::gesture::{Gesture, Tool};
use printready::input::controller::{Controller, ControllerSystems, Hand};
use printready::input::headset::{HeadsetSession, ReadHeadset};
use printready::input::mouse::MouseController;
use printready::input::recording::{self, Replay};
use printready::input::simulator;
use printready::model::current::CurrentModel;
use printready::model::load::OpenModel;
use printready::model::placement::{ModelPlacement, Workspace};
use printready::model::room::PlayArea;
use printready::steps::balance::simulation::{Fall, Simulate, Start};
use printready::steps::gate::GoTo;
use printready::steps::step::Step;
use printready::view::background_work::BackgroundWork;
use printready::view::grab::two_hand_grab;
use printready::view::world_panel::{PANEL_PIXELS, PanelPointer, WorldPanel};
use printready_core::Model;
use printready_core::edit::corrections::History;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Where Monado's simulated controllers are held.
const LEFT_AT: Vec3 = Vec3::new(-0.2, 1.3, -0.5);
const RIGHT_AT: Vec3 = Vec3::new(0.2, 1.3, -0.5);
/// Where the panel shows the "2. One piece" step, in egui points: below the model's name and size
/// and the import step, as the flat screen's panel has it.
const ONE_PIECE_BUTTON: Vec2 = Vec2::new(80.0, 134.0);
/// Frames each part of the rehearsal holds its pose: the tools and the panel see a change a frame
/// or two after it is made.
const HOLD: u32 = 4;
/// Cubes in the large model opened last: 70,008 triangles, the timedemo's 70,000.
const LARGE_BOXES: usize = 5_834;
/// Frames to wait for the session before giving up.
const MOST_FRAMES: u32 = 3000;

fn main() -> ExitCode {
    if let Err(why) = printready::third_party::openxr::probe_runtime() {
        println!("headset test skipped: {why} (it runs under run-with-monado.sh in .ci/run)");
        return ExitCode::SUCCESS;
    }
    // A copy of the sample: the app autosaves the corrections beside the model it opens.
    let folder = tempfile::tempdir().expect("a temporary folder");
    for name in ["seesaw.obj", "seesaw.mtl"] {
        let bundled = printready::sample_model_path().with_file_name(name);
        std::fs::copy(bundled, folder.path().join(name)).expect("the sample copied");
    }
    let recording = folder.path().join("headset.jsonl");
    let mut app = App::new();
    app.add_plugins(AppPlugin {
        model: folder.path().join("seesaw.obj"),
        screenshot: None,
        next_shots: Vec::new(),
        step: Step::Import,
        simulate: false,
        picture: false,
        profile: Default::default(),
        class_folders: Vec::new(),
        models_window_open: false,
        language: printready::text::lang::Language::En,
        headset: true,
        simulator: false,
        inspector: false,
        demo: None,
        record: Some(recording.clone()),
        replay: None,
    })
    .add_systems(Update, rehearse.in_set(ControllerSystems::Read).after(ReadHeadset));
    let exit = app.run();
    // The app, and with it the recording's file, closed.
    drop(app);
    match exit {
        AppExit::Success if REHEARSED.load(Ordering::Relaxed) => match replay_in_the_simulator(&recording) {
            Ok(()) => {
                println!("headset test passed");
                ExitCode::SUCCESS
            }
            Err(why) => {
                eprintln!("headset test failed: {why}");
                ExitCode::FAILURE
            }
        },
        AppExit::Success => {
            eprintln!("headset test failed: the app closed before the rehearsal finished");
            ExitCode::FAILURE
        }
        AppExit::Error(_) => ExitCode::FAILURE,
    }
}

/// Set when the rehearsal's last part is done: only then did the test pass.
static REHEARSED: AtomicBool = AtomicBool::new(false);

/// What the session left before the balance test: the model, its history, the workspace, and the
/// play area the runtime gave (the workspace's start size fits it).
struct Outcome {
    model: Model,
    history: History,
    workspace: Transform,
    play_area: PlayArea,
}

static RECORDED: Mutex<Option<Outcome>> = Mutex::new(None);

/// Replays the session's recording into the simulator, headless, at about the headset's pace (the
/// edits are made in the background, a few frames each), on a fresh copy of the sample with the
/// strut tool the rehearsal picked; the same outcome or what differs.
fn replay_in_the_simulator(recording: &Path) -> Result<(), String> {
    let frames = recording::read(&std::fs::read_to_string(recording).map_err(|e| e.to_string())?)
        .map_err(|e| format!("the recording: {e}"))?;
    std::fs::copy(recording, "target/xr-headset-recording.jsonl").map_err(|e| e.to_string())?;
    let recorded = RECORDED.lock().unwrap().take().ok_or("nothing recorded before the balance test")?;
    let count = frames.len();
    let mut app = common::create_app(printready::sample_model_path());
    app.add_plugins((bevy::input::InputPlugin, simulator::plugin, printready::model::room::plugin))
        .insert_resource(recorded.play_area)
        .insert_resource(Replay::new(frames));
    *app.world_mut().resource_mut::<Tool>() = Tool::Strut;
    common::run_until_loaded(&mut app);
    while !app.world().resource::<Replay>().done() {
        app.update();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    common::run_until_idle(&mut app);
    let world = app.world();
    let (model, history) = (world.resource::<CurrentModel>().model(), &world.resource::<Corrections>().history);
    let workspace = world.resource::<Workspace>().0;
    if (model, history) != (&recorded.model, &recorded.history) {
        return Err(format!("the replay's model and history differ: {history:?}, recorded {:?}", recorded.history));
    }
    let near = workspace.translation.distance(recorded.workspace.translation) < 1e-4
        && workspace.scale.distance(recorded.workspace.scale) < 1e-4
        && workspace.rotation.angle_between(recorded.workspace.rotation) < 1e-3;
    if !near {
        return Err(format!("the replay left the workspace at {workspace:?}, the session at {:?}", recorded.workspace));
    }
    println!("the session's {count} recorded frames replayed in the simulator: the same model, history and workspace");
    Ok(())
}

/// The rehearsal's parts, in order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Part {
    #[default]
    WaitForSession,
    ClickStep,
    DrawStrut,
    UndoWithStick,
    GrabWithBothHands,
    TestTheBalance,
    OpenLargeModel,
}

#[derive(Default)]
struct Rehearsal {
    part: Part,
    /// Frames into the part.
    frame: u32,
    frames: u32,
    /// The model and workspace when the part began.
    model_revision: u64,
    workspace: Transform,
    /// Frames submitted when the part began, and when that was.
    frames_before: u64,
    began: Option<std::time::Instant>,
}

/// What the rehearsal reads and drives.
#[derive(bevy::ecs::system::SystemParam)]
struct Stage<'w, 's> {
    session: Res<'w, HeadsetSession>,
    hands: Query<'w, 's, (&'static mut Controller, &'static mut Transform, Has<Gesture>), Without<MouseController>>,
    panel: Query<'w, 's, (&'static WorldPanel, &'static Transform), Without<Controller>>,
    pointer: Res<'w, PanelPointer>,
    current: Option<Res<'w, CurrentModel>>,
    placement: Option<Res<'w, ModelPlacement>>,
    corrections: Res<'w, Corrections>,
    step: Res<'w, Step>,
    tool: ResMut<'w, Tool>,
    workspace: Res<'w, Workspace>,
    play_area: Res<'w, PlayArea>,
    running: BackgroundWork<'w>,
    steps: MessageWriter<'w, GoTo>,
    simulate: MessageWriter<'w, Simulate>,
    open: MessageWriter<'w, OpenModel>,
    fall: Option<Res<'w, Fall>>,
}

impl Stage<'_, '_> {
    fn hand(&mut self, hand: Hand) -> (Mut<'_, Controller>, Mut<'_, Transform>, bool) {
        self.hands.iter_mut().find(|(c, _, _)| c.hand == hand).expect("a controller per hand")
    }

    /// Puts a hand at `at`, pointing along `towards`, with its trigger, grip and stick as given.
    fn pose(&mut self, hand: Hand, at: Vec3, towards: Vec3, trigger: bool, grip: bool, stick_x: f32) {
        let (mut controller, mut transform, _) = self.hand(hand);
        *transform = Transform::from_translation(at).looking_to(towards, Vec3::Y);
        (controller.trigger, controller.grip, controller.stick) = (trigger, grip, Vec2::new(stick_x, 0.0));
    }

    fn revision(&self) -> u64 {
        self.current.as_ref().map_or(0, |c| c.revision())
    }

    /// The middle of a triangle of the model's part of that name, in the world.
    fn on_part(&self, part: &str) -> Vec3 {
        let model = self.current.as_ref().expect("a model").model();
        let t = model.triangles.iter().find(|t| model.parts[t.part as usize] == part).expect("the part");
        let centre = t.vertices.iter().map(|&v| model.positions[v as usize]).sum::<bevy::math::DVec3>() / 3.0;
        self.placement.as_ref().expect("a model").to_world(centre)
    }
}

fn fail(exit: &mut MessageWriter<AppExit>, why: String) {
    eprintln!("headset test failed: {why}");
    exit.write(AppExit::error());
}

fn rehearse(
    mut stage: Stage,
    mut rehearsal: Local<Rehearsal>,
    mut exit: MessageWriter<AppExit>,
    mut commands: Commands,
    panel_picture: Query<&RenderTarget, With<bevy_egui::PrimaryEguiContext>>,
) {
    rehearsal.frames += 1;
    if rehearsal.frames > MOST_FRAMES {
        return fail(&mut exit, format!("still at {:?} after {MOST_FRAMES} frames", rehearsal.part));
    }
    let frame = rehearsal.frame;
    rehearsal.frame += 1;
    let next = |rehearsal: &mut Rehearsal, stage: &Stage, part: Part| {
        *rehearsal = Rehearsal {
            part,
            frame: 0,
            frames: rehearsal.frames,
            model_revision: stage.revision(),
            workspace: stage.workspace.0,
            frames_before: stage.session.frames_submitted(),
            began: Some(std::time::Instant::now()),
        };
    };
    match rehearsal.part {
        Part::WaitForSession => {
            let tracked = |stage: &mut Stage, hand, at: Vec3| stage.hand(hand).1.translation.distance(at) < 1e-3;
            let ready = stage.session.was_focused()
                && stage.session.frames_submitted() >= 30
                && tracked(&mut stage, Hand::Left, LEFT_AT)
                && tracked(&mut stage, Hand::Right, RIGHT_AT)
                && stage.current.is_some()
                && !stage.running.any();
            if ready {
                println!(
                    "focused, {} frames submitted, the controllers at {LEFT_AT} and {RIGHT_AT}",
                    stage.session.frames_submitted()
                );
                next(&mut rehearsal, &stage, Part::ClickStep);
            }
        }
        Part::ClickStep => {
            let (&WorldPanel { size_m, .. }, &panel) = stage.panel.single().expect("the panel in the world");
            let share = ONE_PIECE_BUTTON / PANEL_PIXELS.as_vec2() - 0.5;
            let button = panel.transform_point(Vec3::new(share.x * size_m.x, -share.y * size_m.y, 0.0));
            let from = button + panel.back() * 0.3;
            let trigger = (HOLD..2 * HOLD).contains(&frame);
            stage.pose(Hand::Right, from, button - from, trigger, false, 0.0);
            if frame == HOLD && stage.pointer.0.is_none_or(|(_, _, at)| at.distance(ONE_PIECE_BUTTON) > 1.0) {
                return fail(&mut exit, format!("the ray at the button points at {:?}", stage.pointer.0));
            }
            if trigger && stage.hand(Hand::Right).2 {
                return fail(&mut exit, "a press on the panel reached the tools".into());
            }
            if frame == 2 * HOLD - 1 {
                // What the child sees on the panel as the trigger goes down, kept as CI's artifact.
                if let Ok(RenderTarget::Image(picture)) = panel_picture.single() {
                    commands
                        .spawn(Screenshot::image(picture.handle.clone()))
                        .observe(save_to_disk("target/xr-panel.png"));
                }
            }
            // The panel is drawn into a texture a frame or more behind the controller, so the
            // click can take a few frames to land (more on a loaded machine's software renderer).
            if frame >= 4 * HOLD && *stage.step == Step::Connectedness {
                println!("the right controller's ray clicked \"One piece\" on the panel");
                next(&mut rehearsal, &stage, Part::DrawStrut);
            } else if frame == 32 * HOLD {
                fail(&mut exit, format!("the click on the panel left the step at {:?}", *stage.step));
            }
        }
        Part::DrawStrut => {
            *stage.tool = Tool::Strut;
            let (board, fulcrum) = (stage.on_part("board"), stage.on_part("fulcrum"));
            let (at, trigger) = match frame / HOLD {
                0 => (board, true),
                1 => ((board + fulcrum) / 2.0, true),
                2 => (fulcrum, true),
                _ => (fulcrum, false),
            };
            stage.pose(Hand::Right, at, Vec3::NEG_Z, trigger, false, 0.0);
            if frame == 5 * HOLD {
                let parts = stage.current.as_ref().map_or(0, |c| c.model().parts.len());
                if stage.revision() != rehearsal.model_revision + 1 || !stage.corrections.history.can_undo() {
                    return fail(&mut exit, format!("no strut from {board} to {fulcrum} ({parts} parts)"));
                }
                println!("the right controller drew a strut from {board} to {fulcrum}: {parts} parts");
                next(&mut rehearsal, &stage, Part::UndoWithStick);
            }
        }
        Part::UndoWithStick => {
            let stick = if frame < HOLD { -1.0 } else { 0.0 };
            stage.pose(Hand::Right, RIGHT_AT, Vec3::NEG_Z, false, false, stick);
            if frame == 3 * HOLD {
                if stage.revision() != rehearsal.model_revision + 1 || !stage.corrections.history.can_redo() {
                    return fail(&mut exit, "the stick pushed left did not undo the strut".into());
                }
                println!("the stick pushed left undid the strut");
                next(&mut rehearsal, &stage, Part::GrabWithBothHands);
            }
        }
        Part::GrabWithBothHands => {
            // Both grips held, then the hands twice as far apart and turned a quarter round.
            let from = [LEFT_AT, RIGHT_AT];
            let middle = (LEFT_AT + RIGHT_AT) / 2.0;
            let to = [middle + Vec3::new(0.0, 0.0, 0.4), middle - Vec3::new(0.0, 0.0, 0.4)];
            let at = if frame < HOLD { from } else { to };
            let grip = frame < 2 * HOLD;
            stage.pose(Hand::Left, at[0], Vec3::NEG_Z, false, grip, 0.0);
            stage.pose(Hand::Right, at[1], Vec3::NEG_Z, false, grip, 0.0);
            if frame == 3 * HOLD {
                let expected = two_hand_grab(rehearsal.workspace, from, to);
                let got = stage.workspace.0;
                let near = got.translation.distance(expected.translation) < 1e-4
                    && got.scale.distance(expected.scale) < 1e-4
                    && got.rotation.angle_between(expected.rotation) < 1e-3;
                if !near {
                    return fail(&mut exit, format!("the grab left the workspace at {got:?}, not {expected:?}"));
                }
                println!("the two-hand grab scaled the workspace to {:.2} and turned it", got.scale.x);
                next(&mut rehearsal, &stage, Part::TestTheBalance);
            }
        }
        Part::TestTheBalance => {
            // The balance test, as its buttons on the panel ask: the seesaw let go on the table.
            if frame == 0 {
                *RECORDED.lock().unwrap() = Some(Outcome {
                    model: stage.current.as_ref().expect("a model").model().clone(),
                    history: stage.corrections.history.clone(),
                    workspace: stage.workspace.0,
                    play_area: *stage.play_area,
                });
                stage.steps.write(GoTo(Step::Balance));
            } else if frame == 1 {
                stage.simulate.write(Simulate::Start(Start::Upright));
            } else if let Some(fall) = stage.fall.as_ref().filter(|f| f.rest_seconds().is_some()) {
                if fall.fell() {
                    return fail(&mut exit, format!("the seesaw fell over in the headset: {} degrees", fall.tilt_deg));
                }
                println!("the seesaw let go in the headset stands: tilted {:.2} degrees", fall.tilt_deg);
                next(&mut rehearsal, &stage, Part::OpenLargeModel);
            }
        }
        Part::OpenLargeModel => {
            // The headset keeps its frames coming while a large model opens and is analysed.
            if frame == 0 {
                let path = stage.current.as_ref().expect("a model").path().with_file_name("boxes-70k.obj");
                std::fs::write(&path, printready::cli::frames::boxes_obj(LARGE_BOXES))
                    .expect("the large model written");
                stage.open.write(OpenModel(path));
                stage.session.restart_gaps();
            } else if frame > 1 && stage.revision() > rehearsal.model_revision && !stage.running.any() {
                let triangles = stage.current.as_ref().map_or(0, |c| c.model().triangles.len());
                println!(
                    "while a {triangles}-triangle model opened and was analysed ({:.1} s): {} frames submitted, the \
                     longest gap between two {:.1} ms",
                    rehearsal.began.map_or(0.0, |began| began.elapsed().as_secs_f64()),
                    stage.session.frames_submitted() - rehearsal.frames_before,
                    stage.session.longest_gap().as_secs_f64() * 1e3
                );
                REHEARSED.store(true, Ordering::Relaxed);
                exit.write(AppExit::Success);
            }
        }
    }
}
