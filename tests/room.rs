//! The headset's room from its scene file: the shipped file is the defaults, a change to the file
//! while the app runs is seen at once (the table moves, the model on it too), and a broken,
//! impossible or missing file keeps the room as it was and says why.

mod common;

use bevy::prelude::*;
use common::{create_app_with, run_until_loaded};
use printready::model::placement::Workspace;
use printready::model::room::{self, ROOM_SCENE, Room, RoomFile, Table};
use std::path::Path;
use std::time::{Duration, Instant};

/// The shipped scene file.
fn shipped() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(ROOM_SCENE)).unwrap()
}

/// The headless app with the room, its assets in `folder`, watched for changes, on the sample.
fn room_app(folder: &Path) -> App {
    let mut app = create_app_with(printready::sample_model_path(), printready::assets_in(folder, true));
    app.add_plugins((room::plugin, printready::view::room::plugin));
    run_until_loaded(&mut app);
    app
}

/// A folder of assets with `scene` as the room's file (none when `None`).
fn assets_with(scene: Option<&str>) -> tempfile::TempDir {
    let folder = tempfile::tempdir().unwrap();
    if let Some(scene) = scene {
        write_scene(folder.path(), scene);
    }
    folder
}

fn write_scene(folder: &Path, scene: &str) {
    let file = folder.join(ROOM_SCENE);
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    std::fs::write(file, scene).unwrap();
}

/// Updates until `done` holds; at most 30 s (the file watcher waits for the writes to settle).
fn run_until(app: &mut App, what: &str, done: impl Fn(&mut World) -> bool) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        app.update();
        if done(app.world_mut()) {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("{what} within 30 s");
}

fn file_read(world: &mut World) -> bool {
    world.resource::<RoomFile>().read
}

fn problem(world: &mut World) -> Option<String> {
    world.resource::<RoomFile>().problem.clone()
}

/// Where the table drawn stands: the top's surface.
fn table_at(world: &mut World) -> Option<Vec3> {
    world.query_filtered::<&Transform, With<Table>>().iter(world).next().map(|t| t.translation)
}

#[test]
fn the_shipped_room_file_is_the_defaults() {
    let mut app = room_app(&printready::assets_folder());
    run_until(&mut app, "the shipped room was read", file_read);
    assert_eq!(problem(app.world_mut()), None);
    assert_eq!(*app.world().resource::<Room>(), Room::default());
}

#[test]
fn a_table_made_higher_in_the_file_while_the_app_runs_moves_with_the_model_on_it() {
    let folder = assets_with(Some(&shipped()));
    let mut app = room_app(folder.path());
    run_until(&mut app, "the room was read", file_read);
    let table = table_at(app.world_mut()).expect("a table");
    assert!((table.y - 0.75).abs() < 1e-6, "{table}");
    let before = app.world().resource::<Workspace>().0.translation;

    write_scene(folder.path(), &shipped().replace("height_m: 0.75", "height_m: 0.9"));
    run_until(&mut app, "the table moved", |world| table_at(world).is_some_and(|t| (t.y - 0.9).abs() < 1e-6));
    let after = app.world().resource::<Workspace>().0.translation;
    assert!((after.y - before.y - 0.15).abs() < 1e-5, "the model starts on the higher table: {before} then {after}");
    assert_eq!(problem(app.world_mut()), None);
}

#[test]
fn a_broken_room_file_keeps_the_room_and_says_where_it_is_wrong() {
    let folder = assets_with(Some(&shipped().replace("height_m: 0.75,", "height_m: 0.75,,")));
    let mut app = room_app(folder.path());
    run_until(&mut app, "the problem was said", |world| problem(world).is_some());
    let said = problem(app.world_mut()).unwrap();
    // The line of the stray comma, as an editor numbers it.
    let line = shipped().lines().position(|l| l.contains("height_m: 0.75")).unwrap() + 1;
    assert!(said.starts_with(ROOM_SCENE) && said.contains(&format!("{line}:")), "{said}");
    assert!(said.ends_with("the room stays as it was"), "{said}");
    assert_eq!(*app.world().resource::<Room>(), Room::default());
    assert!(table_at(app.world_mut()).is_some(), "the default room is drawn");
}

#[test]
fn an_impossible_or_unknown_piece_is_refused_by_name() {
    let folder = assets_with(Some(&shipped().replace("height_m: 0.75", "height_m: -0.75")));
    let mut app = room_app(folder.path());
    run_until(&mut app, "the problem was said", |world| problem(world).is_some());
    let said = problem(app.world_mut()).unwrap();
    assert!(said.contains("Table.height_m must be between 0.3 and 1.5, not -0.75"), "{said}");
    assert_eq!(*app.world().resource::<Room>(), Room::default());

    // Another component of the app's where a piece should be: named, and the room kept.
    write_scene(folder.path(), &shipped().replace("printready::model::room::Floor", "printready::model::room::Sofa"));
    run_until(&mut app, "the unknown piece was named", |world| problem(world).is_some_and(|p| p.contains("Sofa")));
    assert_eq!(*app.world().resource::<Room>(), Room::default());
}

#[test]
fn a_missing_room_file_keeps_the_defaults_and_says_so() {
    let folder = assets_with(None);
    let mut app = room_app(folder.path());
    run_until(&mut app, "the problem was said", |world| problem(world).is_some());
    let said = problem(app.world_mut()).unwrap();
    assert!(said.contains("not found") || said.contains("not exist"), "{said}");
    assert_eq!(*app.world().resource::<Room>(), Room::default());
}
