//! The simulated headset driven as a person at a desktop drives it: key presses, mouse motion,
//! the wheel and the mouse's buttons (never the `Controller` component itself), through the code
//! the headset runs: the stick's undo, a strut drawn, the two-hand grab.

mod common;

use bevy::input::ButtonState;
use bevy::input::keyboard::{Key, KeyboardInput, NativeKey};
use bevy::input::mouse::{MouseButtonInput, MouseMotion, MouseScrollUnit, MouseWheel};
use bevy::prelude::*;
use common::{create_app, make_edit, on_part, run_until_edited, run_until_idle, run_until_loaded};
use printready::editing::history::{Corrections, Edit};
use printready::editing::tools::gesture::Tool;
use printready::input::controller::{Controller, Hand};
use printready::input::recording::{self, Recorder, Replay};
use printready::input::simulator::{self, SimulatedHand, SimulatedHead, Steered};
use printready::model::current::CurrentModel;
use printready::model::library::ClassFolders;
use printready::model::placement::Workspace;
use printready::model::room;
use printready::steps::kept::KeepBesideModels;
use printready::steps::step::Step;
use printready::view::grab::two_hand_grab;
use printready::view::panel;
use printready::view::world_panel::{self, PANEL_PIXELS, PanelPointer, WorldPanel};
use printready_core::edit::corrections::Correction;
use std::path::PathBuf;

/// The headless app with the simulator and Bevy's input, on the sample.
fn simulator_app() -> App {
    simulator_app_with(|_| {})
}

/// The same, with `setup` done before the first frame.
fn simulator_app_with(setup: impl FnOnce(&mut App)) -> App {
    let mut app = create_app(printready::sample_model_path());
    app.add_plugins((bevy::input::InputPlugin, simulator::plugin));
    setup(&mut app);
    run_until_loaded(&mut app);
    app
}

fn key(app: &mut App, key_code: KeyCode, pressed: bool) {
    let state = if pressed { ButtonState::Pressed } else { ButtonState::Released };
    app.world_mut().write_message(KeyboardInput {
        key_code,
        logical_key: Key::Unidentified(NativeKey::Unidentified),
        state,
        text: None,
        repeat: false,
        window: Entity::PLACEHOLDER,
    });
    app.update();
}

fn tap(app: &mut App, key_code: KeyCode) {
    key(app, key_code, true);
    key(app, key_code, false);
}

fn mouse_button(app: &mut App, button: MouseButton, pressed: bool) {
    let state = if pressed { ButtonState::Pressed } else { ButtonState::Released };
    app.world_mut().write_message(MouseButtonInput { button, state, window: Entity::PLACEHOLDER });
    app.update();
}

/// Moves the mouse by `pixels` and turns the wheel by `lines`, in one frame.
fn mouse(app: &mut App, pixels: Vec2, lines: f32) {
    app.world_mut().write_message(MouseMotion { delta: pixels });
    app.world_mut().write_message(MouseWheel {
        unit: MouseScrollUnit::Line,
        x: 0.0,
        y: lines,
        window: Entity::PLACEHOLDER,
        phase: bevy::input::touch::TouchPhase::Moved,
    });
    app.update();
}

fn hand_at(app: &mut App, hand: Hand) -> Vec3 {
    let world = app.world_mut();
    let mut hands = world.query_filtered::<(&Controller, &Transform), With<SimulatedHand>>();
    hands.iter(world).find(|(c, _)| c.hand == hand).map(|(_, t)| t.translation).expect("a simulated hand")
}

/// Moves the right hand (the one picked at the start) to `to` with the mouse and the wheel: across
/// the head's view by pixels, along it by wheel lines.
fn move_right_hand_to(app: &mut App, to: Vec3) {
    let world = app.world_mut();
    let head = *world.query_filtered::<&Transform, With<SimulatedHead>>().single(world).unwrap();
    let way = to - hand_at(app, Hand::Right);
    // The simulator's rates: a millimetre a pixel, 20 mm a wheel line.
    let pixels = Vec2::new(way.dot(*head.right()), -way.dot(*head.up())) / 0.001;
    mouse(app, pixels, way.dot(*head.forward()) / 0.02);
    assert!(hand_at(app, Hand::Right).distance(to) < 1e-4, "the hand went where the mouse took it");
}

/// The strut tool picked, the right hand taken to the board, the mouse's button held while it goes
/// to the fulcrum, and let go; until the strut is made.
fn draw_a_strut_from_board_to_fulcrum(app: &mut App) {
    *app.world_mut().resource_mut::<Tool>() = Tool::Strut;
    let (board, fulcrum) = (on_part(app, "board"), on_part(app, "fulcrum"));
    move_right_hand_to(app, board);
    mouse_button(app, MouseButton::Left, true);
    move_right_hand_to(app, fulcrum);
    mouse_button(app, MouseButton::Left, false);
    run_until_edited(app);
}

#[test]
fn z_pushes_the_picked_hands_stick_left_and_undoes() {
    let mut app = simulator_app();
    let original = app.world().resource::<CurrentModel>().model().clone();
    make_edit(&mut app, Edit::Apply(Correction::AddPedestal { height: 2.0 }));
    key(&mut app, KeyCode::KeyZ, true);
    key(&mut app, KeyCode::KeyZ, false);
    run_until_edited(&mut app);
    assert_eq!(app.world().resource::<CurrentModel>().model(), &original, "the pedestal undone");
    assert!(app.world().resource::<Corrections>().history.can_redo());
}

#[test]
fn the_mouse_draws_a_strut_with_the_right_hand() {
    let mut app = simulator_app();
    let parts = app.world().resource::<CurrentModel>().model().parts.len();
    draw_a_strut_from_board_to_fulcrum(&mut app);
    assert_eq!(app.world().resource::<CurrentModel>().model().parts.len(), parts + 1, "a strut from board to fulcrum");
}

#[test]
fn both_hands_gripped_and_spread_scale_the_workspace_as_the_grab_says() {
    let mut app = simulator_app();
    tap(&mut app, KeyCode::Tab);
    tap(&mut app, KeyCode::Tab);
    assert_eq!(*app.world().resource::<Steered>(), Steered::Both);
    let start = app.world().resource::<Workspace>().0;
    let from = [hand_at(&mut app, Hand::Left), hand_at(&mut app, Hand::Right)];
    key(&mut app, KeyCode::KeyG, true);
    mouse(&mut app, Vec2::new(100.0, 0.0), 0.0);
    app.update();
    let to = [hand_at(&mut app, Hand::Left), hand_at(&mut app, Hand::Right)];
    key(&mut app, KeyCode::KeyG, false);
    // A hundred pixels right: each hand 10 cm along the head's right, away from the other.
    let world = app.world_mut();
    let right = *world.query_filtered::<&Transform, With<SimulatedHead>>().single(world).unwrap().right();
    let spread = [from[0] - right * 0.1, from[1] + right * 0.1];
    assert!(to[0].distance(spread[0]) < 1e-4 && to[1].distance(spread[1]) < 1e-4, "spread apart: {to:?}");
    let expected = two_hand_grab(start, from, to);
    let got = app.world().resource::<Workspace>().0;
    assert!(got.scale.distance(expected.scale) < 1e-4 && got.translation.distance(expected.translation) < 1e-4);
    let ratio = to[1].distance(to[0]) / from[1].distance(from[0]);
    assert!(ratio > 1.3 && (got.scale.x / start.scale.x - ratio).abs() < 1e-3, "scaled by {ratio}: {got:?}");
}

/// The panels on the world panel, their egui without a renderer: the window's messages, no window.
fn with_the_world_panel(app: &mut App) {
    let no_window = bevy::window::WindowPlugin {
        primary_window: None,
        exit_condition: bevy::window::ExitCondition::DontExit,
        ..default()
    };
    app.init_asset::<Image>().init_asset::<bevy::shader::Shader>().add_plugins((
        no_window,
        room::plugin,
        panel::plugin,
        world_panel::plugin,
    ));
}

#[test]
fn the_right_hand_aimed_at_the_world_panel_clicks_its_step_button() {
    let mut app = simulator_app_with(|app| {
        with_the_world_panel(app);
    });
    run_until_idle(&mut app);
    let world = app.world_mut();
    let (&WorldPanel { size_m, .. }, &panel) = world.query::<(&WorldPanel, &Transform)>().single(world).unwrap();
    // "2. One piece" on the panel, where the flat screen's panel has it; the hand 10 cm in front
    // of it, still pointing along -z as it started, so its ray meets the button.
    let share = Vec2::new(80.0, 134.0) / PANEL_PIXELS.as_vec2() - 0.5;
    let button = panel.transform_point(Vec3::new(share.x * size_m.x, -share.y * size_m.y, 0.0));
    move_right_hand_to(&mut app, button + Vec3::Z * 0.1);
    app.update();
    let pointed = app.world().resource::<PanelPointer>().0;
    assert!(pointed.is_some_and(|(_, at, _)| at.distance(button) < 1e-3), "the ray is on the button: {pointed:?}");
    assert_eq!(*app.world().resource::<Step>(), Step::Import);
    mouse_button(&mut app, MouseButton::Left, true);
    mouse_button(&mut app, MouseButton::Left, false);
    for _ in 0..3 {
        app.update();
    }
    assert_eq!(*app.world().resource::<Step>(), Step::Connectedness, "the click went to the panel's button");
}

/// The texts the world panel's egui drew last, each with its top left corner in panel points.
#[derive(Resource, Default)]
struct PanelTexts(Vec<(String, Vec2)>);

/// The panel's size as its egui context's screen: without a renderer, nothing tells bevy_egui the
/// size of the image the panel's camera draws into (the Models window is anchored to its right).
fn panel_sized_screen(mut inputs: Query<&mut bevy_egui::EguiInput>) {
    for mut input in &mut inputs {
        input.0.screen_rect = Some(bevy_egui::egui::Rect::from_min_size(
            bevy_egui::egui::Pos2::ZERO,
            bevy_egui::egui::vec2(PANEL_PIXELS.x as f32, PANEL_PIXELS.y as f32),
        ));
    }
}

/// Keeps what the panel's egui pass drew before bevy_egui hands it to the renderer.
fn keep_panel_texts(outputs: Query<&bevy_egui::EguiFullOutput>, mut kept: ResMut<PanelTexts>) {
    use bevy_egui::egui::epaint::Shape;
    let Some(output) = outputs.iter().find_map(|o| o.0.as_ref()) else { return };
    let mut shapes: Vec<Shape> = output.shapes.iter().map(|c| c.shape.clone()).collect();
    kept.0.clear();
    while let Some(shape) = shapes.pop() {
        match shape {
            Shape::Vec(inner) => shapes.extend(inner),
            Shape::Text(text) => kept.0.push((text.galley.text().to_owned(), Vec2::new(text.pos.x, text.pos.y))),
            _ => {}
        }
    }
}

#[test]
fn the_right_hand_aimed_at_a_model_in_the_world_panels_models_window_opens_it() {
    let class = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/class");
    let mut app = simulator_app_with(|app| {
        with_the_world_panel(app);
        // The bundled class is opened where it is: nothing kept beside it.
        app.insert_resource(panel::ModelsWindowOpen(true))
            .insert_resource(ClassFolders(vec![class.clone()]))
            .insert_resource(KeepBesideModels(false))
            .init_resource::<PanelTexts>()
            .add_systems(
                PreUpdate,
                panel_sized_screen
                    .after(bevy_egui::EguiPreUpdateSet::ProcessInput)
                    .before(bevy_egui::EguiPreUpdateSet::BeginPass),
            )
            .add_systems(
                PostUpdate,
                keep_panel_texts
                    .after(bevy_egui::EguiPostUpdateSet::EndPass)
                    .before(bevy_egui::EguiPostUpdateSet::ProcessOutput),
            );
    });
    run_until_idle(&mut app);
    let mut seesaw = None;
    for _ in 0..100 {
        app.update();
        seesaw =
            app.world().resource::<PanelTexts>().0.iter().find(|(t, _)| t.starts_with("Seesaw")).map(|(_, at)| *at);
        if seesaw.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let at = seesaw.expect("the Models window on the world panel lists the seesaw's save");
    let world = app.world_mut();
    let (&WorldPanel { size_m, .. }, &panel) = world.query::<(&WorldPanel, &Transform)>().single(world).unwrap();
    let share = (at + Vec2::new(6.0, 6.0)) / PANEL_PIXELS.as_vec2() - 0.5;
    let row = panel.transform_point(Vec3::new(share.x * size_m.x, -share.y * size_m.y, 0.0));
    move_right_hand_to(&mut app, row + Vec3::Z * 0.1);
    app.update();
    mouse_button(&mut app, MouseButton::Left, true);
    mouse_button(&mut app, MouseButton::Left, false);
    let save = class.join("Seesaw/model-triangulated.obj");
    for _ in 0..400 {
        app.update();
        if app.world().resource::<CurrentModel>().path() == save {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert_eq!(app.world().resource::<CurrentModel>().path(), save, "the click on the row opened the save");
}

/// What a session leaves: the model, its history and the workspace.
fn outcome(app: &App) -> (printready_core::Model, printready_core::edit::corrections::History, Transform) {
    let world = app.world();
    let model = world.resource::<CurrentModel>().model().clone();
    (model, world.resource::<Corrections>().history.clone(), world.resource::<Workspace>().0)
}

#[test]
fn a_recording_made_in_the_simulator_replays_to_the_same_model_history_and_workspace() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("session.jsonl");
    let mut app = simulator_app_with(|app| {
        app.insert_resource(Recorder::create(&file).unwrap());
    });
    draw_a_strut_from_board_to_fulcrum(&mut app);
    tap(&mut app, KeyCode::Tab);
    tap(&mut app, KeyCode::Tab);
    key(&mut app, KeyCode::KeyG, true);
    mouse(&mut app, Vec2::new(60.0, -20.0), 0.0);
    key(&mut app, KeyCode::KeyG, false);
    run_until_idle(&mut app);
    let recorded = outcome(&app);
    assert!(recorded.1.can_undo(), "the strut was made");
    drop(app);

    let frames = recording::read(&std::fs::read_to_string(&file).unwrap()).expect("a recording it reads");
    let mut app = simulator_app_with(|app| {
        app.insert_resource(Replay::new(frames));
        *app.world_mut().resource_mut::<Tool>() = Tool::Strut;
    });
    while !app.world().resource::<Replay>().done() {
        app.update();
    }
    run_until_idle(&mut app);
    let (model, history, workspace) = outcome(&app);
    assert_eq!((&model, &history), (&recorded.0, &recorded.1), "the same model and history");
    assert!(
        workspace.translation.distance(recorded.2.translation) < 1e-5
            && workspace.scale.distance(recorded.2.scale) < 1e-5
    );
}

#[test]
fn a_damaged_recording_is_refused_with_the_line_that_is_wrong() {
    let good = r#"{"head":null,"hands":[]}"#;
    assert_eq!(recording::read(&format!("{{\"printready_recording\":1}}\n{good}\n{good}\n")).unwrap().len(), 2);
    let broken =
        format!("{{\"printready_recording\":1}}\n{good}\n{{\"head\":null,\"hands\":[{{\"hand\":\"middle\"}}]}}\n");
    assert_eq!(recording::read(&broken).unwrap_err().line, 3);
    assert_eq!(recording::read("{\"printready_recording\":2}").unwrap_err().line, 1);
    assert_eq!(recording::read("v 0 0 0").unwrap_err().line, 1);
    assert_eq!(recording::read("").unwrap_err().line, 1);
}

#[test]
fn a_flat_screen_session_records_the_mouse_controller_as_the_right_hand() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("flat.jsonl");
    let mut app = create_app(printready::sample_model_path());
    app.insert_resource(Recorder::create(&file).unwrap());
    run_until_loaded(&mut app);
    app.update();
    let frames = recording::read(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let hands: Vec<_> = frames.last().expect("frames once the model is open").hands.iter().map(|h| h.hand).collect();
    assert_eq!(hands, vec![recording::HandName::Right], "the mouse's controller, and no head");
    assert!(frames.iter().all(|f| f.head.is_none()));
}
