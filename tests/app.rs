//! Headless tests of the app's plugins (MinimalPlugins, `App::update`). One file: every test
//! binary links all of Bevy.

use bevy::prelude::*;
use printready::balance::{self, BalanceAnalysis};
use printready::connectedness::{self, ConnectednessAnalysis};
use printready::model::{self, CurrentModel, LoadStatus, ModelChanged, ModelSource, ModelView};
use printready::strength::{self, StrengthAnalysis};
use std::path::PathBuf;
use std::time::Duration;

/// The app without a window: what every plugin test starts from.
fn create_app(source: PathBuf) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default()))
        .init_asset::<Mesh>()
        .init_asset::<StandardMaterial>()
        .insert_resource(ModelSource(source))
        .add_plugins((model::plugin, connectedness::plugin, balance::plugin, strength::plugin));
    app
}

fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models").join(name)
}

/// Updates until the analyses running in the background have finished (at most 20 s).
fn run_until_idle(app: &mut App) {
    for _ in 0..2000 {
        app.update();
        let world = app.world();
        let busy = world.resource::<ConnectednessAnalysis>().busy()
            || world.resource::<BalanceAnalysis>().busy()
            || world.resource::<StrengthAnalysis>().busy();
        if !busy {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("the analysis did not finish");
}

fn sent_changes(app: &App) -> Vec<ModelChanged> {
    let messages = app.world().resource::<Messages<ModelChanged>>();
    messages.get_cursor().read(messages).copied().collect()
}

#[test]
fn loading_the_sample_sends_model_changed_and_shows_it() {
    let mut app = create_app(printready::sample_model_path());
    app.update();
    assert_eq!(sent_changes(&app), vec![ModelChanged { revision: 1 }]);
    let current = app.world().resource::<CurrentModel>();
    assert_eq!(current.model.triangles.len(), 24);
    assert_eq!(current.model.parts, vec!["fulcrum", "board"]);
    assert!(matches!(app.world().resource::<LoadStatus>(), LoadStatus::Loaded { warnings } if warnings.is_empty()));

    let world = app.world_mut();
    let mut views = world.query_filtered::<&Mesh3d, With<ModelView>>();
    let handle = views.single(world).expect("one model view").0.clone();
    let meshes = world.resource::<Assets<Mesh>>();
    assert_eq!(meshes.get(&handle).unwrap().count_vertices(), 72, "three corners per triangle");
}

#[test]
fn an_unreadable_file_is_reported_and_nothing_panics() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0\nf 1 2 3\n").unwrap();
    let mut app = create_app(path.clone());
    app.update();
    assert!(app.world().get_resource::<CurrentModel>().is_none());
    assert!(sent_changes(&app).is_empty());
    match app.world().resource::<LoadStatus>() {
        LoadStatus::Failed { path: failed, message } => {
            assert_eq!(failed, &path);
            assert!(message.starts_with("line 2:"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn model_changed_gives_a_connectedness_result_and_colours_the_pieces() {
    let mut app = create_app(asset("edge-towers.obj"));
    app.update();
    assert!(app.world().resource::<ConnectednessAnalysis>().busy(), "the analysis runs in the background");
    run_until_idle(&mut app);
    let (revision, result) = app.world().resource::<ConnectednessAnalysis>().result.clone().expect("a result");
    assert_eq!((revision, result.groups), (1, 2));

    let world = app.world_mut();
    let handle = world.query_filtered::<&Mesh3d, With<ModelView>>().single(world).unwrap().0.clone();
    let mesh = world.resource::<Assets<Mesh>>().get(&handle).unwrap();
    let Some(bevy::mesh::VertexAttributeValues::Float32x4(colours)) = mesh.attribute(Mesh::ATTRIBUTE_COLOR) else {
        panic!("no colours")
    };
    let red = |c: &[f32; 4]| c[0] > 0.5 && c[1] < 0.1;
    let green = |c: &[f32; 4]| c[1] > 0.4 && c[0] < 0.1;
    assert!(colours.iter().any(red) && colours.iter().any(green), "main piece green, the other red");
}

#[test]
fn a_result_for_a_stale_model_is_dropped() {
    let mut app = create_app(asset("edge-towers.obj"));
    app.update();
    // The model changes (a correction, say) while the analysis of revision 1 runs.
    app.world_mut().resource_mut::<CurrentModel>().revision = 2;
    run_until_idle(&mut app);
    assert!(app.world().resource::<ConnectednessAnalysis>().result.is_none());
}

#[test]
fn balance_results_follow_the_model() {
    let mut app = create_app(printready::sample_model_path());
    run_until_idle(&mut app);
    let seesaw = app.world().resource::<BalanceAnalysis>().current(1).cloned().expect("a result");
    assert!(seesaw.approved && seesaw.tip_angle_deg > 5.0);

    let mut app = create_app(asset("leaning-tower.obj"));
    run_until_idle(&mut app);
    let tower = app.world().resource::<BalanceAnalysis>().current(1).cloned().expect("a result");
    assert!(!tower.approved && tower.margin_mm < 0.0);
}

#[test]
fn strength_results_follow_the_model() {
    let mut app = create_app(printready::sample_model_path());
    run_until_idle(&mut app);
    let seesaw = app.world().resource::<StrengthAnalysis>().current(1).cloned().expect("a result");
    assert!(seesaw.approved, "{}", seesaw.summary());

    let mut app = create_app(asset("thin-post.obj"));
    run_until_idle(&mut app);
    let post = app.world().resource::<StrengthAnalysis>().current(1).cloned().expect("a result");
    assert!(!post.approved && !post.thin_regions.is_empty(), "{}", post.summary());
}

#[test]
fn the_analyses_of_a_revision_share_one_solid() {
    let mut app = create_app(asset("thin-post.obj"));
    run_until_idle(&mut app);
    let current = app.world().resource::<CurrentModel>();
    // Nothing but the analyses builds it: three ran, one solid is there.
    let solid = current.solid.built().expect("the analyses built the solid");
    assert!(solid.filled_cells() > 0);
    assert!(app.world().resource::<StrengthAnalysis>().current(current.revision).is_some());
}
