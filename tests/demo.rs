//! The open day's demo, headless: it goes through the folder's models one after another, each as
//! far as its checks let it, lets each fall in the balance test, starts again from the first; a
//! visitor's key takes over until a pause as long as the demo waits; nothing is written beside the
//! models.

mod common;

use bevy::prelude::*;
use bevy_rapier3d::plugin::TimestepMode;
use common::{asset, copy_model, create_app};
use printready::steps::balance::simulation::{self, Fall};
use printready::steps::step::Step;
use printready::view::demo::{self, Demo, DemoPace, Stage, demo_models};
use std::path::Path;
use std::time::{Duration, Instant};

/// The demo of `folder`'s models, at a brisk pace, with Bevy's input for the visitor.
fn demo_app(folder: &Path, pace: DemoPace) -> App {
    let models = demo_models(folder).unwrap();
    let mut app = create_app(models[0].clone());
    app.add_plugins((bevy::input::InputPlugin, demo::plugin))
        .insert_resource(Demo::new(models))
        .insert_resource(pace)
        .insert_resource(TimestepMode::Fixed { dt: simulation::FIXED_STEP_S, substeps: 4 });
    app
}

/// Updates until `done` holds, noting each stage the demo goes to (with the model shown, and
/// whether the model fell in a fall just watched); at most `seconds`.
fn run_noting(app: &mut App, seconds: u64, done: impl Fn(&[(usize, Stage)]) -> bool) -> Vec<(usize, Stage, bool)> {
    let mut seen: Vec<(usize, Stage, bool)> = Vec::new();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(seconds) {
        app.update();
        let demo = app.world().resource::<Demo>();
        let fell = app.world().get_resource::<Fall>().is_some_and(Fall::fell);
        let now = (demo.shown, demo.stage);
        match seen.last_mut() {
            Some((shown, stage, fell_before)) if (*shown, *stage) == now => *fell_before |= fell,
            _ => seen.push((now.0, now.1, fell)),
        }
        let stages: Vec<(usize, Stage)> = seen.iter().map(|&(m, s, _)| (m, s)).collect();
        if done(&stages) {
            return seen;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the demo did not get there in {seconds} s: {seen:?}");
}

fn two_models() -> tempfile::TempDir {
    let folder = tempfile::tempdir().unwrap();
    for name in ["cube.obj", "leaning-tower.obj"] {
        copy_model(&asset(name), &folder.path().join(name));
    }
    folder
}

fn files_in(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(folder).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn the_demo_shows_each_model_as_far_as_it_gets_lets_it_fall_and_starts_again() {
    let folder = two_models();
    let before = files_in(folder.path());
    let mut app = demo_app(folder.path(), DemoPace { step_s: 0.2, fall_s: 6.0, idle_s: 60.0 });
    // Until the first model is shown again after the second.
    let seen = run_noting(&mut app, 120, |stages| {
        stages.iter().any(|&(m, _)| m == 1) && stages.last().is_some_and(|&(m, s)| m == 0 && s != Stage::Opening)
    });
    let stages: Vec<(usize, Stage)> = seen.iter().map(|&(m, s, _)| (m, s)).collect();
    let showing = |m: usize, step: Step| (m, Stage::Showing(step));
    // The cube passes every check: every step, and it stands in the balance test.
    let cube = [
        (0, Stage::Opening),
        showing(0, Step::Import),
        showing(0, Step::Connectedness),
        showing(0, Step::Balance),
        (0, Stage::Falling),
        showing(0, Step::Strength),
        showing(0, Step::Export),
    ];
    // The leaning tower is one piece but falls over: it goes no further than the balance test.
    let tower = [
        (1, Stage::Opening),
        showing(1, Step::Import),
        showing(1, Step::Connectedness),
        showing(1, Step::Balance),
        (1, Stage::Falling),
        (0, Stage::Opening),
        showing(0, Step::Import),
    ];
    assert_eq!(stages, [&cube[..], &tower[..]].concat());
    let fell = |m: usize| seen.iter().any(|&(shown, stage, fell)| shown == m && stage == Stage::Falling && fell);
    assert!(!fell(0) && fell(1), "the cube stands and the tower falls: {seen:?}");
    assert_eq!(files_in(folder.path()), before, "nothing written beside the models");
}

#[test]
fn a_visitor_takes_over_and_the_demo_starts_again_from_the_first_model_when_they_stop() {
    let folder = two_models();
    let mut app = demo_app(folder.path(), DemoPace { step_s: 0.2, fall_s: 6.0, idle_s: 1.0 });
    run_noting(&mut app, 60, |stages| stages.last() == Some(&(0, Stage::Showing(Step::Connectedness))));
    // A key held: the visitor has the app, the demo waits.
    app.world_mut().resource_mut::<ButtonInput<KeyCode>>().press(KeyCode::Space);
    app.update();
    assert!(matches!(app.world().resource::<Demo>().stage, Stage::Visitor { .. }));
    let held = Instant::now();
    while held.elapsed() < Duration::from_millis(1500) {
        app.update();
        assert!(matches!(app.world().resource::<Demo>().stage, Stage::Visitor { .. }), "held, the visitor keeps it");
        std::thread::sleep(Duration::from_millis(10));
    }
    // Let go: after the pause the demo starts again at the first model.
    app.world_mut().resource_mut::<ButtonInput<KeyCode>>().release(KeyCode::Space);
    let seen = run_noting(&mut app, 30, |stages| stages.last() == Some(&(0, Stage::Showing(Step::Import))));
    assert!(seen.iter().any(|&(m, s, _)| m == 0 && s == Stage::Opening), "{seen:?}");
}

#[test]
fn a_folder_without_models_is_refused_by_name() {
    let empty = tempfile::tempdir().unwrap();
    let refused = demo_models(empty.path()).unwrap_err();
    assert!(refused.contains("no .obj models") && refused.contains(&empty.path().display().to_string()), "{refused}");
    assert!(demo_models(Path::new("/no/such/folder")).unwrap_err().starts_with("/no/such/folder"));
}
