//! Headless tests of the app's plugins (MinimalPlugins, `App::update`). Few files: every test
//! binary links all of Bevy; the soak has its own (it counts the process's memory).

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_egui::egui;
use bevy_egui::input::EguiInputEvent;
use bevy_rapier3d::plugin::TimestepMode;
use printready::editing::autosave::{self, Restore, RestoreOffer, SetAside, autosave_path, set_aside_path};
use printready::editing::history::{Corrections, Edit, Editing};
use printready::editing::tools::draft::{Draft, DraftView};
use printready::editing::tools::gesture::Tool;
use printready::editing::tools::pedestal::PedestalHeight;
use printready::editing::tools::strut::StrutPreview;
use printready::input::controller::Controller;
use printready::model::current::{CurrentModel, ModelChanged, ModelOpened, Profile};
use printready::model::library::{ClassFolders, Library};
use printready::model::load::{LoadStatus, Loading, OpenModel, TriangleLimit};
use printready::model::mesh::ModelView;
use printready::model::placement::{ModelPlacement, Workspace};
use printready::schedule::AppSystems;
use printready::steps::balance::analysis::{BalanceAnalysis, BalanceFirstLook};
use printready::steps::balance::simulation::{self, Fall, Simulate, Start};
use printready::steps::connectedness::{ConnectednessAnalysis, ConnectednessFirstLook, PointedPiece, piece_marks};
use printready::steps::export::{ExportPrint, PrintExport};
use printready::steps::gate::{GoTo, StartStep};
use printready::steps::step::StepColours;
use printready::steps::step::{OnlyTheStepShown, Step};
use printready::steps::strength::analysis::{StrengthAnalysis, StrengthFirstLook};
use printready::steps::strength::cross_section::{CrossSection, CutView};
use printready::steps::suggestions::{NoSuggestions, SuggestionsAnalysis};
use printready::text::lang::{Language, Texts};
use printready::text::problems::LoadError;
use printready::text::words::{self, Medium};
use printready::view::world_panel::{self, PanelPointer, WorldPanel};
use printready_core::edit::corrections::{Correction, History};
use printready_core::edit::suggestions::Aim;
use printready_core::io::library::Verdicts;
mod common;

use common::{asset, copy_model, create_app, make_edit, on_part, run_until_edited, run_until_idle, run_until_loaded};
use std::path::PathBuf;
use std::time::Duration;

fn sent_changes(app: &App) -> Vec<ModelChanged> {
    let messages = app.world().resource::<Messages<ModelChanged>>();
    messages.get_cursor().read(messages).copied().collect()
}

/// Updates until the frame the model read in the background arrives in.
fn until_the_model_arrives(app: &mut App) {
    while app.world().get_resource::<CurrentModel>().is_none() {
        app.update();
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn loading_the_sample_sends_model_changed_and_shows_it() {
    let mut app = create_app(printready::sample_model_path());
    until_the_model_arrives(&mut app);
    assert_eq!(sent_changes(&app), vec![ModelChanged { revision: 1 }]);
    run_until_loaded(&mut app);
    let current = app.world().resource::<CurrentModel>();
    assert_eq!(current.model().triangles.len(), 24);
    assert_eq!(current.model().parts, vec!["fulcrum", "board"]);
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
    run_until_loaded(&mut app);
    assert!(app.world().get_resource::<CurrentModel>().is_none());
    assert!(sent_changes(&app).is_empty());
    match app.world().resource::<LoadStatus>() {
        LoadStatus::Failed { path: failed, error } => {
            assert_eq!(failed, &path);
            let message = error.to_string();
            assert!(message.starts_with("line 2:"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn model_changed_gives_a_connectedness_result_and_colours_the_pieces() {
    let mut app = create_app(asset("edge-towers.obj"));
    app.insert_resource(Step::Connectedness);
    until_the_model_arrives(&mut app);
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

/// The colours of the shown model's mesh, one per corner.
fn shown_colours(app: &mut App) -> Vec<[f32; 4]> {
    let world = app.world_mut();
    let handle = world.query_filtered::<&Mesh3d, With<ModelView>>().single(world).unwrap().0.clone();
    match world.resource::<Assets<Mesh>>().get(&handle).unwrap().attribute(Mesh::ATTRIBUTE_COLOR) {
        Some(bevy::mesh::VertexAttributeValues::Float32x4(colours)) => colours.clone(),
        other => panic!("no colours: {other:?}"),
    }
}

#[test]
fn the_model_is_painted_in_the_colours_of_the_step_asked_for_last() {
    let mut app = create_app(asset("edge-towers.obj"));
    run_until_idle(&mut app);
    let own = shown_colours(&mut app);
    // To the pieces' colours and straight back, before the first painting is done.
    app.insert_resource(Step::Connectedness);
    app.update();
    app.insert_resource(Step::Import);
    run_until_idle(&mut app);
    assert_eq!(shown_colours(&mut app), own, "the model's own colours, not the pieces' painted a moment before");
    app.insert_resource(Step::Connectedness);
    run_until_idle(&mut app);
    assert_ne!(shown_colours(&mut app), own, "the pieces' colours");
}

#[test]
fn edits_asked_for_one_after_another_are_made_in_the_background_in_order() {
    let mut app = create_app(printready::sample_model_path());
    run_until_idle(&mut app);
    let original = app.world().resource::<CurrentModel>().model().clone();
    let pedestal = Correction::AddPedestal { height: 2.0 };
    let mut expected = original.clone();
    History::default().apply(&mut expected, pedestal.clone()).unwrap();
    for edit in [Edit::Apply(pedestal), Edit::Undo, Edit::Redo] {
        app.world_mut().write_message(edit);
        app.update();
        assert!(app.world().resource::<Editing>().busy(), "made in the background");
    }
    run_until_edited(&mut app);
    let current = app.world().resource::<CurrentModel>();
    assert_eq!(current.model(), &expected, "the pedestal, undone, then made again");
    let history = &app.world().resource::<Corrections>().history;
    assert!(history.can_undo() && !history.can_redo());
}

/// The calling thread's nice value, from `/proc`.
#[cfg(target_os = "linux")]
fn thread_nice() -> i64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap();
    // After the name in parentheses, the fields from the third on; the nice value is the 19th.
    let fields: Vec<&str> = stat[stat.rfind(')').unwrap() + 2..].split(' ').collect();
    fields[19 - 3].parse().unwrap()
}

#[cfg(target_os = "linux")]
#[test]
fn the_work_in_the_background_gives_way_to_the_frame() {
    let _app = create_app(printready::sample_model_path());
    let frame = thread_nice();
    let analyses = bevy::tasks::block_on(bevy::tasks::AsyncComputeTaskPool::get().spawn(async { thread_nice() }));
    let saves = bevy::tasks::block_on(bevy::tasks::IoTaskPool::get().spawn(async { thread_nice() }));
    assert!(
        analyses > frame && saves > frame,
        "the background's threads at {analyses} and {saves}, the frame's {frame}"
    );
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
    assert!(seesaw.approved, "{}", words::strength(&Texts::default(), &seesaw, Medium::Plain));

    let mut app = create_app(asset("thin-post.obj"));
    run_until_idle(&mut app);
    let post = app.world().resource::<StrengthAnalysis>().current(1).cloned().expect("a result");
    assert!(
        !post.approved && !post.thin_regions.is_empty(),
        "{}",
        words::strength(&Texts::default(), &post, Medium::Plain)
    );
}

#[test]
fn the_analyses_of_a_revision_share_one_solid() {
    let mut app = create_app(asset("thin-post.obj"));
    run_until_idle(&mut app);
    let current = app.world().resource::<CurrentModel>();
    // Nothing but the analyses builds it: three ran, one solid is there.
    let solid = current.solid().built().expect("the analyses built the solid");
    assert!(solid.filled_cells() > 0);
    assert!(app.world().resource::<StrengthAnalysis>().current(current.revision()).is_some());
}

/// Moves the controller's tip to `at` with its trigger as given, and updates until any edit the
/// tool asked for is made.
fn drive(app: &mut App, controller: Entity, at: Vec3, trigger: bool) {
    let mut entity = app.world_mut().entity_mut(controller);
    entity.get_mut::<Transform>().unwrap().translation = at;
    entity.get_mut::<Controller>().unwrap().trigger = trigger;
    app.update();
    run_until_edited(app);
}

#[test]
fn a_controller_draws_a_strut_and_undo_takes_it_back() {
    let mut app = create_app(printready::sample_model_path());
    run_until_loaded(&mut app);
    let original = app.world().resource::<CurrentModel>().model().clone();
    let controller = app.world_mut().spawn(Controller::default()).id();
    let (from, to) = (on_part(&app, "fulcrum"), on_part(&app, "board"));

    drive(&mut app, controller, from, true);
    drive(&mut app, controller, (from + to) / 2.0, true);
    let world = app.world_mut();
    assert_eq!(world.query_filtered::<(), With<StrutPreview>>().iter(world).count(), 1, "the strut is previewed");
    drive(&mut app, controller, to, false);

    let current = app.world().resource::<CurrentModel>();
    assert_eq!(current.revision(), 2);
    assert!(current.model().triangles.len() > original.triangles.len(), "the strut is in the model");
    assert_eq!(current.model().parts.len(), original.parts.len() + 1);
    let world = app.world_mut();
    assert_eq!(world.query_filtered::<(), With<StrutPreview>>().iter(world).count(), 0);

    make_edit(&mut app, Edit::Undo);
    let current = app.world().resource::<CurrentModel>();
    assert_eq!((current.revision(), current.model()), (3, &original), "undo restores the model exactly");
    assert!(app.world().resource::<Corrections>().history.can_redo());
}

#[test]
fn a_click_with_the_delete_tool_removes_the_piece() {
    let mut app = create_app(asset("floating-roof.obj"));
    run_until_loaded(&mut app);
    let before = app.world().resource::<CurrentModel>().model().triangles.len();
    *app.world_mut().resource_mut::<Tool>() = Tool::Delete;
    let controller = app.world_mut().spawn(Controller::default()).id();
    let roof = on_part(&app, "roof");
    drive(&mut app, controller, roof, true);
    drive(&mut app, controller, roof, false);
    let model = &app.world().resource::<CurrentModel>().model();
    assert_eq!(model.triangles.len(), before - 12, "the roof's box is gone");
    assert!(!model.triangles.iter().any(|t| model.parts[t.part as usize] == "roof"));
}

#[test]
fn a_press_away_from_the_model_does_nothing() {
    let mut app = create_app(printready::sample_model_path());
    run_until_loaded(&mut app);
    let controller = app.world_mut().spawn(Controller::default()).id();
    let board = on_part(&app, "board");
    drive(&mut app, controller, Vec3::new(1.0, 1.0, 1.0), true);
    drive(&mut app, controller, board, false);
    assert_eq!(app.world().resource::<CurrentModel>().revision(), 1);
}

#[test]
fn suggestions_follow_the_analyses_and_one_click_applies_one() {
    let mut app = create_app(asset("floating-roof.obj"));
    run_until_idle(&mut app);
    let offered = app.world().resource::<SuggestionsAnalysis>().current(1).cloned().expect("suggestions");
    let strut = offered.first().expect("a strut for the roof").correction.clone();
    app.world_mut().write_message(Edit::Apply(strut));
    run_until_idle(&mut app);
    let revision = app.world().resource::<CurrentModel>().revision();
    assert_eq!(revision, 2);
    let connected = app.world().resource::<ConnectednessAnalysis>().current(revision).cloned().expect("a result");
    assert_eq!(connected.groups, 1, "the roof is joined");
}

#[test]
fn where_nothing_shows_them_no_suggestions_are_worked_out() {
    let mut app = create_app(asset("floating-roof.obj"));
    app.insert_resource(NoSuggestions);
    run_until_idle(&mut app);
    assert!(app.world().resource::<ConnectednessAnalysis>().current(1).is_some_and(|c| !c.approved));
    assert!(app.world().resource::<SuggestionsAnalysis>().result.is_none());
}

#[test]
fn the_stepper_refuses_a_rejected_step_and_advances_on_an_approved_one() {
    let mut app = create_app(asset("floating-roof.obj"));
    run_until_idle(&mut app);
    let go_to = |app: &mut App, step: Step| {
        app.world_mut().write_message(GoTo(step));
        app.update();
        *app.world().resource::<Step>()
    };
    assert_eq!(go_to(&mut app, Step::Connectedness), Step::Connectedness, "the import approves");
    assert_eq!(go_to(&mut app, Step::Balance), Step::Connectedness, "the roof floats: no way on");
    assert_eq!(go_to(&mut app, Step::Export), Step::Connectedness);
    assert_eq!(go_to(&mut app, Step::Import), Step::Import, "going back is always allowed");

    let mut app = create_app(printready::sample_model_path());
    run_until_idle(&mut app);
    for step in [Step::Connectedness, Step::Balance, Step::Strength, Step::Export] {
        assert_eq!(go_to(&mut app, step), step, "the seesaw passes every check");
    }
}

/// The seesaw at the export step, a strut drawn in the air above it, undone and redone: each
/// time a check rejects it the child is back at that check; approved again, the child stays there.
#[test]
fn a_step_that_stops_approving_takes_the_child_back_to_it() {
    let mut app = create_app(printready::sample_model_path());
    run_until_idle(&mut app);
    for step in [Step::Connectedness, Step::Balance, Step::Strength, Step::Export] {
        app.world_mut().write_message(GoTo(step));
        app.update();
    }
    assert_eq!(*app.world().resource::<Step>(), Step::Export);
    let step_after = |app: &mut App, edit: Edit| {
        app.world_mut().write_message(edit);
        app.update();
        run_until_idle(app);
        *app.world().resource::<Step>()
    };
    let in_the_air =
        Correction::AddStrut { from: DVec3::new(-10.0, 80.0, 0.0), to: DVec3::new(10.0, 80.0, 0.0), radius: 1.5 };
    assert_eq!(step_after(&mut app, Edit::Apply(in_the_air)), Step::Connectedness, "a piece floats: not ready");
    assert_eq!(step_after(&mut app, Edit::Undo), Step::Connectedness, "approved again, the child goes on by hand");
    app.world_mut().write_message(GoTo(Step::Export));
    app.update();
    assert_eq!(*app.world().resource::<Step>(), Step::Export);
    assert_eq!(step_after(&mut app, Edit::Redo), Step::Connectedness, "a redo that breaks it, too");
}

#[test]
fn another_model_starts_at_the_import_or_at_the_start_step_asked_for() {
    let mut app = create_app(asset("seesaw.obj"));
    run_until_loaded(&mut app);
    app.insert_resource(Step::Connectedness);
    app.world_mut().write_message(OpenModel(asset("cube.obj")));
    run_until_loaded(&mut app);
    assert_eq!(*app.world().resource::<Step>(), Step::Import);
    // The class report's pictures ask each next model to start at the step its picture shows.
    app.insert_resource(StartStep(Step::Connectedness));
    app.world_mut().write_message(OpenModel(asset("seesaw.obj")));
    run_until_loaded(&mut app);
    assert_eq!(*app.world().resource::<Step>(), Step::Connectedness);
}

#[test]
fn a_model_opened_at_a_start_step_is_analysed_there_though_the_one_before_was_sent_back() {
    // The class report's next picture: the model before is rejected at connectedness, so the gate
    // holds the app there until the next model opens at its step.
    let mut app = create_app(asset("loose-pieces.obj"));
    app.insert_resource(OnlyTheStepShown).insert_resource(Step::Connectedness);
    run_until_idle(&mut app);
    app.insert_resource(Step::Strength).insert_resource(StartStep(Step::Strength));
    app.world_mut().write_message(OpenModel(asset("slide.obj")));
    run_until_idle(&mut app);
    let revision = app.world().resource::<CurrentModel>().revision();
    assert_eq!(*app.world().resource::<Step>(), Step::Strength);
    assert!(
        app.world().resource::<StrengthFirstLook>().current(revision).is_some(),
        "the strength step's analysis ran"
    );
}

#[test]
fn a_rejected_model_opened_at_the_export_step_is_taken_to_the_check_it_fails() {
    let mut app = create_app(asset("floating-roof.obj"));
    app.insert_resource(Step::Export);
    run_until_idle(&mut app);
    assert_eq!(*app.world().resource::<Step>(), Step::Connectedness);
}

#[test]
fn export_saves_the_print_beside_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("seesaw.obj");
    std::fs::copy(printready::sample_model_path(), &model).unwrap();
    std::fs::copy(printready::sample_model_path().with_extension("mtl"), model.with_extension("mtl")).unwrap();
    let mut app = create_app(model);
    run_until_loaded(&mut app);
    app.world_mut().write_message(ExportPrint);
    app.update();
    for _ in 0..2000 {
        if !app.world().resource::<PrintExport>().busy() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
        app.update();
    }
    let done = app.world().resource::<PrintExport>().current(1).cloned().expect("an export").expect("saved");
    assert_eq!(done.files, vec![dir.path().join("seesaw-print.stl")]);
    assert!(done.files[0].is_file());
}

/// Copies a bundled model and its MTL into `dir` under `name`.
/// Updates for a while with the clock running, so the browser rescans (in the background) several
/// times over.
fn rescan(app: &mut App) {
    for _ in 0..20 {
        std::thread::sleep(Duration::from_millis(5));
        app.update();
    }
}

#[test]
fn the_browser_sees_a_new_file_and_opens_the_open_one_again_when_it_changes() {
    let dir = tempfile::tempdir().unwrap();
    let open = copy_model(&asset("seesaw.obj"), &dir.path().join("seesaw.obj"));
    std::fs::create_dir(dir.path().join(".printready")).unwrap();
    copy_model(&asset("seesaw.obj"), &dir.path().join(".printready/autosave.obj"));
    let mut app = create_app(open.clone());
    run_until_loaded(&mut app);
    rescan(&mut app);
    let listed = |app: &App| -> Vec<PathBuf> {
        app.world().resource::<Library>().found.models.iter().map(|m| m.file.clone()).collect()
    };
    assert_eq!(listed(&app), vec![open.clone()], "autosaves are not listed");

    std::thread::sleep(Duration::from_millis(20));
    let tower = copy_model(&asset("leaning-tower.obj"), &dir.path().join("tower.obj"));
    rescan(&mut app);
    assert_eq!(listed(&app), vec![tower, open.clone()], "newest first");

    // The child saves the open model again in Blocks: it opens again by itself.
    let revision = app.world().resource::<CurrentModel>().revision();
    std::thread::sleep(Duration::from_millis(20));
    std::fs::copy(asset("floating-roof.obj"), &open).unwrap();
    // The rescan sees it, and the file is read again in the background.
    for _ in 0..400 {
        rescan(&mut app);
        if app.world().resource::<CurrentModel>().revision() > revision {
            break;
        }
    }
    let current = app.world().resource::<CurrentModel>();
    assert_eq!((current.path().to_path_buf(), current.model().triangles.len()), (open, 48));
    assert!(current.revision() > revision);
}

#[test]
fn the_verdicts_of_a_model_as_opened_are_kept_beside_it_for_the_models_window() {
    let mut app = create_app(asset("leaning-tower.obj"));
    run_until_idle(&mut app);
    rescan(&mut app);
    let open = app.world().resource::<CurrentModel>().path().to_path_buf();
    let kept = open.parent().unwrap().join(".printready/checks/leaning-tower.obj.json");
    for _ in 0..200 {
        if kept.is_file() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(kept.is_file(), "{} kept", kept.display());
    rescan(&mut app);
    let found = &app.world().resource::<Library>().found;
    let tower = found.models.iter().find(|m| m.file == open).unwrap();
    assert_eq!(tower.verdicts, Some(Verdicts { one_piece: true, stands: false, strong: true }), "it falls over");
}

#[test]
fn a_class_folder_in_blocks_layout_lists_each_save_once_by_its_folder_and_the_autosaves_apart() {
    let class = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/class");
    let mut app = create_app(asset("seesaw.obj"));
    app.insert_resource(ClassFolders(vec![class.clone()]));
    run_until_loaded(&mut app);
    rescan(&mut app);
    let found = &app.world().resource::<Library>().found;
    let mut names: Vec<&str> =
        found.models.iter().filter(|m| m.file.starts_with(&class)).map(|m| m.name.as_str()).collect();
    names.sort();
    assert_eq!(names, ["Floating roof", "Leaning tower", "Seesaw", "overhang.glb", "slide.gltf", "thin-wall.stl"]);
    let blocks_pictures =
        found.models.iter().filter(|m| m.thumbnail.as_ref().is_some_and(|t| t.ends_with("thumbnail.png")));
    assert_eq!(blocks_pictures.count(), 3);
    assert_eq!(found.autosaves.len(), 2);
}

#[test]
fn the_pedestal_slider_shows_the_model_with_it_and_adds_it() {
    let mut app = create_app(asset("leaning-tower.obj"));
    run_until_loaded(&mut app);
    let before = app.world().resource::<CurrentModel>().model().triangles.len();
    app.world_mut().resource_mut::<PedestalHeight>().0 = 8.0;
    // The preview is made in the background.
    for _ in 0..400 {
        app.update();
        let world = app.world_mut();
        if world.query_filtered::<(), With<DraftView>>().iter(world).count() > 0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let world = app.world_mut();
    assert_eq!(world.query_filtered::<(), With<DraftView>>().iter(world).count(), 1, "the preview is shown");
    let hidden = world.query_filtered::<&Visibility, With<ModelView>>().single(world).unwrap();
    assert_eq!(*hidden, Visibility::Hidden, "in place of the model");
    assert_eq!(app.world().resource::<CurrentModel>().revision(), 1, "a preview changes nothing");

    let correction = app.world().resource::<Draft>().0.clone().expect("a pedestal drafted");
    app.world_mut().write_message(Edit::Apply(correction));
    app.world_mut().resource_mut::<PedestalHeight>().0 = 0.0;
    app.update();
    run_until_edited(&mut app);
    let current = app.world().resource::<CurrentModel>();
    assert!(current.model().triangles.len() > before && current.revision() == 2);
    let world = app.world_mut();
    assert_eq!(world.query_filtered::<(), With<DraftView>>().iter(world).count(), 0);
}

#[test]
fn a_cross_section_through_the_thin_post_shows_its_area_and_weakness() {
    let mut app = create_app(asset("thin-post.obj"));
    *app.world_mut().resource_mut::<CrossSection>() = CrossSection { shown: true, axis: 1, along: 0.8 };
    run_until_idle(&mut app);
    app.update();
    let view = app.world().resource::<CutView>();
    let (revision, section) = view.section.as_ref().expect("a section");
    assert_eq!((*revision, section.regions.len()), (1, 1), "one region: the post");
    // The 0.4 mm post of a model 70 mm tall printed 100 mm tall: 0.57 mm square, 0.33 mm2.
    assert!((section.area() - 0.327).abs() < 0.01, "{} mm2", section.area());
    assert!(view.safety_factor.is_some_and(|f| f < 1.0), "the post would break: {:?}", view.safety_factor);
}

#[test]
fn the_strength_step_colours_by_the_finite_elements_once_they_judge_and_shows_them_on_the_cut() {
    let cantilever = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/cantilever.obj");
    let mut app = create_app(cantilever);
    // Across the arm, halfway along the model's depth.
    *app.world_mut().resource_mut::<CrossSection>() = CrossSection { shown: true, axis: 2, along: 0.5 };
    run_until_idle(&mut app);
    app.update();
    let world = app.world();
    let first = world.resource::<StrengthFirstLook>().current(1).expect("a first look");
    let verdict = world.resource::<StrengthAnalysis>().current(1).expect("a verdict");
    assert!(first.elements.is_none(), "the first look is the sections'");
    assert!(verdict.elements.is_some(), "the solve judges the cantilever: {:?}", verdict.finite_elements);
    let current = world.resource::<CurrentModel>();
    let scale = current.model().print_scale(world.resource::<Profile>().0.target_size_mm);
    let by_elements = verdict.triangle_safety_factors(current.model(), scale);
    assert_ne!(by_elements, first.triangle_safety_factors(current.model(), scale));
    let colours = world.resource::<StepColours>().current(Step::Strength, 1).expect("the step's colours");
    assert_eq!(**colours, printready::palette::strength_colours(&by_elements), "coloured by the elements");
    let view = world.resource::<CutView>();
    assert!(!view.elements.squares.is_empty(), "the elements on the cut are drawn");
    let lowest = view.elements.squares.iter().map(|(_, _, f)| *f).min_by(f64::total_cmp);
    assert_eq!(view.safety_factor, lowest, "the cut holds as its weakest element");
}

#[test]
fn the_strength_verdict_and_the_fixes_wait_for_the_solve_while_the_first_look_is_shown() {
    use bevy::ecs::system::RunSystemOnce;
    use printready::steps::gate::Verdicts;
    let mut app = create_app(asset("thin-post.obj"));
    for _ in 0..2000 {
        app.update();
        if app.world().resource::<StrengthFirstLook>().current(1).is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let world = app.world_mut();
    assert!(world.resource::<StrengthFirstLook>().current(1).is_some(), "the first look came");
    // The solve starts when the first look is in, so it cannot be done in the same frame.
    assert!(world.resource::<StrengthAnalysis>().current(1).is_none());
    let verdict = world.run_system_once(|verdicts: Verdicts| verdicts.of(Step::Strength)).unwrap();
    assert_eq!(verdict, None, "the step is still being analysed");
    assert!(world.resource::<SuggestionsAnalysis>().current(1).is_none(), "no fixes before the verdict");
    run_until_idle(&mut app);
    let verdict = app.world_mut().run_system_once(|verdicts: Verdicts| verdicts.of(Step::Strength)).unwrap();
    assert_eq!(verdict, Some(false), "the thin post is rejected");
}

#[test]
fn where_only_the_step_shown_is_analysed_no_other_analysis_runs() {
    for shown in Step::ALL {
        // The seesaw passes every check, so the step stays where it is put.
        let mut app = create_app(printready::sample_model_path());
        app.insert_resource(OnlyTheStepShown).insert_resource(shown);
        run_until_idle(&mut app);
        let world = app.world();
        let analysed = [
            (Step::Connectedness, world.resource::<ConnectednessAnalysis>().current(1).is_some()),
            (Step::Balance, world.resource::<BalanceAnalysis>().current(1).is_some()),
            (Step::Strength, world.resource::<StrengthFirstLook>().current(1).is_some()),
            (Step::Strength, world.resource::<StrengthAnalysis>().current(1).is_some()),
        ];
        for (step, done) in analysed {
            assert_eq!(done, step == shown, "{step:?}'s analysis with {shown:?} shown");
        }
        assert_eq!(*world.resource::<Step>(), shown, "the step shown stays");
    }
}

#[test]
fn results_that_need_no_solid_come_no_later_than_the_whole_analysis() {
    let mut app = create_app(asset("floating-roof.obj"));
    let (mut connected, mut balanced) = (false, false);
    for _ in 0..2000 {
        app.update();
        let world = app.world();
        if world.resource::<ConnectednessAnalysis>().current(1).is_some() && !connected {
            connected = true;
            let modelled = world.resource::<ConnectednessFirstLook>().current(1).expect("components as modelled");
            assert_eq!(modelled.groups, 2, "the roof and its frame");
        }
        if world.resource::<BalanceAnalysis>().current(1).is_some() && !balanced {
            balanced = true;
            let first_look = world.resource::<BalanceFirstLook>().current(1).expect("the thesis's estimate");
            assert!(first_look.tip_angle_deg.is_finite());
        }
        if connected && balanced {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the analyses did not finish");
}

#[test]
fn two_hands_pulled_apart_scale_the_workspace_and_the_tools_follow() {
    let mut app = create_app(printready::sample_model_path());
    run_until_loaded(&mut app);
    let (left, right) = (Vec3::new(-0.1, 0.0, 0.3), Vec3::new(0.1, 0.0, 0.3));
    let hands = [left, right].map(|at| {
        app.world_mut().spawn((Controller { grip: true, ..default() }, Transform::from_translation(at))).id()
    });
    app.update();
    // The hands twice as far apart, about the same midpoint.
    for (hand, at) in hands.iter().zip([left * Vec3::new(2.0, 1.0, 1.0), right * Vec3::new(2.0, 1.0, 1.0)]) {
        app.world_mut().entity_mut(*hand).get_mut::<Transform>().unwrap().translation = at;
    }
    app.update();
    app.update();
    let workspace = app.world().resource::<Workspace>().0;
    assert!((workspace.scale.x - 2.0).abs() < 1e-5, "{workspace:?}");
    assert!(workspace.translation.distance(Vec3::new(0.0, 0.0, -0.3)) < 1e-5, "scaled about the hands' midpoint");
    let world = app.world_mut();
    let view = *world.query_filtered::<&Transform, With<ModelView>>().single(world).unwrap();
    let placement = app.world().resource::<ModelPlacement>();
    assert_eq!(view, placement.transform, "the model is shown where the tools see it");
    // A point on the model still maps back onto the model.
    let on_board = on_part(&app, "board");
    assert!(placement.nearest_triangle(on_board, 1e-4).is_some());

    for hand in hands {
        app.world_mut().entity_mut(hand).get_mut::<Controller>().unwrap().grip = false;
    }
    app.update();
    assert_eq!(app.world().resource::<Workspace>().0, workspace, "letting go leaves it where it is");
}

#[test]
fn the_stick_pushed_left_undoes_and_right_redoes_once_per_push() {
    let mut app = create_app(printready::sample_model_path());
    run_until_loaded(&mut app);
    let original = app.world().resource::<CurrentModel>().model().clone();
    let pedestal = printready_core::edit::corrections::Correction::AddPedestal { height: 2.0 };
    make_edit(&mut app, Edit::Apply(pedestal));
    let corrected = app.world().resource::<CurrentModel>().model().clone();
    let hand = app.world_mut().spawn(Controller::default()).id();
    let push = |app: &mut App, x: f32| {
        app.world_mut().entity_mut(hand).get_mut::<Controller>().unwrap().stick = Vec2::new(x, 0.0);
        app.update();
        run_until_edited(app);
    };
    push(&mut app, -1.0);
    push(&mut app, -1.0);
    assert_eq!(app.world().resource::<CurrentModel>().model(), &original, "one undo for one push held");
    push(&mut app, 0.0);
    push(&mut app, 1.0);
    assert_eq!(app.world().resource::<CurrentModel>().model(), &corrected, "redo on the right");
}

#[test]
fn a_controller_aimed_at_the_world_panel_clicks_it_and_the_tools_never_see_the_press() {
    let mut app = create_app(printready::sample_model_path());
    app.init_asset::<Image>()
        .add_message::<EguiInputEvent>()
        .add_plugins((printready::model::room::plugin, world_panel::plugin));
    app.update();
    let world = app.world_mut();
    let (panel, &at) = world.query::<(&WorldPanel, &Transform)>().single(world).unwrap();
    let panel = *panel;
    // Aimed at the panel's middle from 30 cm in front of it, and pressed.
    let from = at.translation + at.back() * 0.3;
    let controller = app
        .world_mut()
        .spawn((Controller::default(), Transform::from_translation(from).looking_at(at.translation, Vec3::Y)))
        .id();
    let press = |app: &mut App, trigger: bool| {
        app.world_mut().get_mut::<Controller>(controller).unwrap().trigger = trigger;
        app.update();
        let world = app.world_mut();
        let events: Vec<egui::Event> = world
            .resource_mut::<Messages<EguiInputEvent>>()
            .drain()
            .filter(|e| e.context == panel.context)
            .map(|e| e.event)
            .collect();
        (events, world.get::<Controller>(controller).unwrap().trigger)
    };
    let middle = egui::pos2(450.0, 360.0);
    let near_middle = |pos: &egui::Pos2| pos.distance(middle) < 1e-3;
    let (events, tools_see) = press(&mut app, true);
    assert!(
        matches!(&events[..], [egui::Event::PointerMoved(to), egui::Event::PointerButton { pos, pressed: true, .. }]
            if near_middle(to) && near_middle(pos)),
        "the pointer is moved to the middle, then pressed: {events:?}"
    );
    assert!(!tools_see, "the press belongs to the panel");
    let hit = app.world().resource::<PanelPointer>().0.map(|(e, world, _)| (e, world));
    assert_eq!(hit.map(|(e, _)| e), Some(controller));
    assert!(hit.unwrap().1.distance(at.translation) < 1e-5);
    // Still held while turned away from the panel: still the panel's, let go where it was.
    app.world_mut().get_mut::<Transform>(controller).unwrap().rotate_y(std::f32::consts::PI);
    let (events, tools_see) = press(&mut app, true);
    assert_eq!(events, [egui::Event::PointerGone]);
    assert!(!tools_see);
    let (events, _) = press(&mut app, false);
    assert!(
        matches!(&events[..], [egui::Event::PointerButton { pressed: false, pos, .. }] if near_middle(pos)),
        "{events:?}"
    );
    // A press away from the panel goes to the tools.
    let (events, tools_see) = press(&mut app, true);
    assert!(events.is_empty() && tools_see);
}

/// The app with the balance simulation, stepping a sixtieth of a second each update.
fn create_app_with_physics(source: PathBuf) -> App {
    let mut app = create_app(source);
    app.insert_resource(TimestepMode::Fixed { dt: simulation::FIXED_STEP_S, substeps: 4 });
    app
}

/// Lets the model go from the balance step and runs until it comes to rest, at least three and at
/// most ten simulated seconds.
fn drop_until_at_rest(app: &mut App, start: Start) -> (bool, f32) {
    run_until_idle(app);
    app.world_mut().write_message(GoTo(Step::Balance));
    app.world_mut().write_message(Simulate::Start(start));
    // Let go once its hull is worked out in the background.
    run_until_idle(app);
    for frame in 0..(10.0 / simulation::FIXED_STEP_S) as usize {
        app.update();
        let at_rest = app.world().resource::<Fall>().rest_seconds().is_some();
        if at_rest && frame as f32 * simulation::FIXED_STEP_S >= 3.0 {
            break;
        }
    }
    let fall = app.world().resource::<Fall>();
    (fall.fell(), fall.tilt_deg)
}

#[test]
fn rapier_tips_an_unbalanced_model_and_closing_puts_it_back_without_a_new_analysis() {
    let mut app = create_app_with_physics(asset("leaning-tower.obj"));
    let (fell, tilt) = drop_until_at_rest(&mut app, Start::Upright);
    assert!(fell && tilt > 45.0, "the tower lies down: {tilt} degrees");
    let world = app.world_mut();
    let shown = *world.query_filtered::<&Transform, With<ModelView>>().single(world).unwrap();
    let placed = app.world().resource::<ModelPlacement>().transform;
    assert!(shown.rotation.angle_between(placed.rotation) > 0.7, "the model is shown where it fell");

    let revision = app.world().resource::<CurrentModel>().revision();
    app.world_mut().write_message(Simulate::Close);
    app.update();
    assert!(app.world().get_resource::<Fall>().is_none());
    let world = app.world_mut();
    let shown = *world.query_filtered::<&Transform, With<ModelView>>().single(world).unwrap();
    assert_eq!(shown, placed, "back in its place");
    assert_eq!(app.world().resource::<CurrentModel>().revision(), revision, "no new revision");
    assert!(!app.world().resource::<BalanceAnalysis>().busy(), "and no new analysis");
}

#[test]
fn rapier_leaves_a_balanced_model_standing_even_after_a_nudge() {
    for start in [Start::Upright, Start::Nudged] {
        let mut app = create_app_with_physics(printready::sample_model_path());
        let (fell, tilt) = drop_until_at_rest(&mut app, start);
        assert!(!fell && tilt < 1.0, "{start:?}: {tilt} degrees");
    }
}

/// The sample, copied into `dir` (the app autosaves beside the model it opens).
fn seesaw_copy_in(dir: &std::path::Path) -> PathBuf {
    copy_model(&asset("seesaw.obj"), &dir.join("seesaw.obj"))
}

#[test]
fn an_app_dropped_mid_session_offers_its_corrections_back_undoable_and_declining_forgets_them() {
    let dir = tempfile::tempdir().unwrap();
    let model = seesaw_copy_in(dir.path());
    let original_file = std::fs::read(&model).unwrap();
    let strut =
        Correction::AddStrut { from: DVec3::new(-40.0, 32.0, 0.0), to: DVec3::new(0.0, 10.0, 12.0), radius: 1.5 };
    // The app is dropped without closing: as a killed process, nothing more is written.
    let corrected = corrected_and_saved(&model, strut);
    assert_eq!(std::fs::read(&model).unwrap(), original_file, "the original is never written over");

    let mut app = create_app(model.clone());
    run_until_loaded(&mut app);
    app.update();
    let offer = app.world().get_resource::<RestoreOffer>().expect("the saved corrections are offered");
    assert_eq!(offer.saved.history.corrections().count(), 1);
    app.world_mut().write_message(Restore::Accept);
    app.update();
    assert_eq!(app.world().resource::<CurrentModel>().model(), &corrected, "restored as it was");
    assert!(app.world().resource::<Corrections>().history.can_undo(), "and the strut can be undone");
    assert!(app.world().get_resource::<RestoreOffer>().is_none());

    // Starting afresh forgets the autosave.
    let mut app = create_app(model.clone());
    run_until_loaded(&mut app);
    app.update();
    app.world_mut().write_message(Restore::Decline);
    app.update();
    assert!(!autosave_path(&model).exists());
}

/// The model at `model` with `correction` made in an app that autosaves it: the corrected model.
fn corrected_and_saved(model: &std::path::Path, correction: Correction) -> printready_core::Model {
    let mut app = create_app(model.to_path_buf());
    run_until_loaded(&mut app);
    app.world_mut().write_message(Edit::Apply(correction));
    app.update();
    let saved = autosave_path(model);
    for _ in 0..500 {
        app.update();
        if saved.is_file() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(saved.is_file(), "saved in .printready beside the model");
    app.world().resource::<CurrentModel>().model().clone()
}

#[test]
fn an_autosave_of_another_version_of_the_file_is_set_aside_and_never_offered() {
    let dir = tempfile::tempdir().unwrap();
    let model = seesaw_copy_in(dir.path());
    let strut =
        Correction::AddStrut { from: DVec3::new(-40.0, 32.0, 0.0), to: DVec3::new(0.0, 10.0, 12.0), radius: 1.5 };
    corrected_and_saved(&model, strut);
    let saved_at = serde_json::from_str::<autosave::Autosave>(&std::fs::read_to_string(autosave_path(&model)).unwrap())
        .unwrap()
        .saved_unix_s;
    // Blocks saves a changed model under the same name.
    std::fs::copy(asset("slide.obj"), &model).unwrap();
    let mut app = create_app(model.clone());
    run_until_loaded(&mut app);
    app.update();
    assert!(app.world().get_resource::<RestoreOffer>().is_none(), "not offered over the newer model");
    assert_eq!(app.world().resource::<CurrentModel>().model().triangles.len(), 72, "the slide, as Blocks saved it");
    let aside = app.world().resource::<SetAside>().file.clone();
    assert_eq!(aside, set_aside_path(&autosave_path(&model), saved_at));
    assert!(aside.is_file() && !autosave_path(&model).exists(), "the old corrections kept aside");
}

/// The edits of the killed session below, in order: struts, every fourth an undo.
fn killed_session_edit(i: u64) -> Edit {
    if i % 4 == 3 {
        Edit::Undo
    } else {
        let from = DVec3::new(-40.0 + i as f64, 32.0, 0.0);
        Edit::Apply(Correction::AddStrut { from, to: DVec3::new(0.0, 10.0, 12.0), radius: 1.5 })
    }
}

/// Set in the child process of the test below: the model it edits until it is killed.
const KILLED_SESSION_MODEL: &str = "PRINTREADY_KILLED_SESSION_MODEL";

/// A real process editing a model is killed (SIGKILL, at moments it may be writing): a new app
/// offers what it had saved, which is the model and history of a revision it reached, no older
/// than the last save it reported, and restores it. The child is this test binary run again.
#[test]
fn a_process_killed_mid_session_loses_no_saved_correction() {
    if let Some(model) = std::env::var_os(KILLED_SESSION_MODEL) {
        edit_until_killed(PathBuf::from(model));
    }
    for delay_ms in [0, 2, 5, 11, 23] {
        kill_a_session_and_restore(Duration::from_millis(delay_ms));
    }
}

/// One child killed `delay` after it reported its sixth save.
fn kill_a_session_and_restore(delay: Duration) {
    let dir = tempfile::tempdir().unwrap();
    let model = seesaw_copy_in(dir.path());
    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "a_process_killed_mid_session_loses_no_saved_correction", "--nocapture"])
        .env(KILLED_SESSION_MODEL, &model)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Kept open until the kill: a child writing to a closed pipe would stop by itself.
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(child.stdout.take().unwrap()));
    let mut last_saved = 0;
    while last_saved < 6 {
        let Some(line) = lines.next() else { break };
        if let Some(revision) = line.unwrap().strip_prefix("saved revision ") {
            last_saved = revision.parse().unwrap();
        }
    }
    assert!(last_saved >= 6, "the child stopped before saving six edits");
    std::thread::sleep(delay);
    child.kill().unwrap();
    child.wait().unwrap();

    let mut app = create_app(model.clone());
    run_until_loaded(&mut app);
    app.update();
    let offer = app.world().get_resource::<RestoreOffer>().expect("the saved corrections are offered").clone();
    let revision = offer.saved.history.revision();
    assert!(revision >= last_saved, "revision {revision} is older than the last save reported, {last_saved}");
    // The same edits replayed here give the saved model and history.
    let (mut replayed, mut history) = (app.world().resource::<CurrentModel>().model().clone(), History::default());
    for i in 0..revision {
        match killed_session_edit(i) {
            Edit::Apply(correction) => history.apply(&mut replayed, correction).unwrap(),
            Edit::Undo => assert!(history.undo(&mut replayed)),
            Edit::Redo => unreachable!("the killed session never redoes"),
        }
    }
    assert_eq!(offer.saved.history, history, "the history of revision {revision}");
    assert_eq!(offer.saved.model, replayed, "the model of revision {revision}");
    app.world_mut().write_message(Restore::Accept);
    app.update();
    assert_eq!(app.world().resource::<CurrentModel>().model(), &replayed, "restored");
}

/// The child's part: edits and reports each edit once its autosave is on disk, until killed.
fn edit_until_killed(model: PathBuf) -> ! {
    let mut app = create_app(model.clone());
    run_until_idle(&mut app);
    let saved_revision = || {
        let text = std::fs::read_to_string(autosave_path(&model)).ok()?;
        Some(serde_json::from_str::<autosave::Autosave>(&text).ok()?.history.revision())
    };
    for i in 0.. {
        make_edit(&mut app, killed_session_edit(i));
        let revision = app.world().resource::<Corrections>().history.revision();
        while saved_revision() != Some(revision) {
            app.update();
            std::thread::sleep(Duration::from_millis(5));
        }
        println!("saved revision {revision}");
    }
    unreachable!("killed first")
}

#[test]
fn a_model_over_the_triangle_limit_is_refused_with_the_reason_and_the_model_in_hand_kept() {
    let mut app = create_app(printready::sample_model_path());
    run_until_loaded(&mut app);
    let seesaw = app.world().resource::<CurrentModel>().model().clone();
    app.insert_resource(TriangleLimit(30));
    app.world_mut().write_message(OpenModel(asset("slide.obj")));
    run_until_loaded(&mut app);
    match app.world().resource::<LoadStatus>() {
        LoadStatus::Failed { error, .. } => {
            assert_eq!(error, &LoadError::TooManyTriangles { triangles: 72, limit: 30 });
        }
        other => panic!("not refused: {other:?}"),
    }
    assert_eq!(app.world().resource::<CurrentModel>().model(), &seesaw, "the model in hand is kept");
}

/// The number after `before` in `text`, as millimetres.
fn mm_after(text: &str, before: &str) -> f64 {
    let rest = &text[text.find(before).unwrap_or_else(|| panic!("'{before}' in \"{text}\"")) + before.len()..];
    rest.split_whitespace().next().unwrap().replace(',', ".").parse().unwrap()
}

#[test]
fn each_loose_piece_is_marked_however_small_and_its_fix_says_which_piece_where_and_how_big() {
    let mut app = create_app(asset("loose-pieces.obj"));
    run_until_idle(&mut app);
    let world = app.world();
    let current = world.resource::<CurrentModel>();
    let revision = current.revision();
    let pieces = world.resource::<ConnectednessAnalysis>().current(revision).expect("the pieces");
    assert_eq!((pieces.groups, pieces.floating_groups), (4, 2));

    // A ring around every piece but the main one, big enough to see: the pointed one picked out.
    let placement = world.resource::<ModelPlacement>();
    let marks = piece_marks(pieces, placement, PointedPiece(Some(2)));
    assert_eq!(marks.iter().map(|m| m.piece).collect::<Vec<_>>(), [1, 2, 3]);
    for mark in &marks {
        let piece = &pieces.group_list[mark.piece];
        let least = placement.marker(1.0 / 20.0);
        assert!(mark.radius >= least && mark.radius <= 2.0 * least, "{mark:?}: too small to find, or too big");
        let half = placement.print_length(piece.extent_mm / 2.0);
        assert!(half > 2.0 * least || mark.radius >= half, "{mark:?} is inside its piece");
        assert!(mark.centre.distance(placement.report_point(piece.centroid_mm)) < 1e-6);
    }
    assert_eq!(marks.iter().filter(|m| m.pointed).map(|m| m.piece).collect::<Vec<_>>(), [2]);

    // Each fix names its piece by the number beside its ring, where it is and how big, in both
    // languages: the block standing apart (the one on the plate comes first), then the specks.
    let profile = &world.resource::<Profile>().0;
    let mm_per_unit = current.model().print_scale(profile.target_size_mm);
    let offered = world.resource::<SuggestionsAnalysis>().current(revision).expect("the fixes");
    let joins: Vec<_> = offered.iter().filter(|s| matches!(s.aim, Aim::JoinPiece { .. })).collect();
    assert_eq!(joins.len(), 3);
    let said = |language| -> Vec<String> {
        let t = Texts::of(language);
        let on =
            words::OnModel { model: current.model(), bounds: current.bounds(), profile, pieces: &pieces.group_list };
        joins.iter().map(|s| words::suggestion(&t, s, on)).collect()
    };
    let (english, dutch) = (said(Language::En), said(Language::Nl));
    let expected = [
        ("piece 2 ", "it stands apart low down on the right and is", "stuk 2 ", "het staat los laag rechts en is", 4.0),
        ("piece 3 ", "it floats high up on the left and is", "stuk 3 ", "het zweeft hoog links en is", 3.0),
        ("piece 4 ", "it floats halfway up at the front and is", "stuk 4 ", "het zweeft halverwege vooraan en is", 2.0),
    ];
    for ((en, nl), (number, place, nummer, plek, size)) in english.iter().zip(&dutch).zip(expected) {
        assert!(en.contains(number) && en.contains(place), "{en}");
        assert!(nl.contains(nummer) && nl.contains(plek), "{nl}");
        // The size at print scale, to within the solid's cells.
        let cell = pieces.solid_cell_mm;
        for (text, before) in [(en, place), (nl, plek)] {
            let mm = mm_after(text, before);
            assert!((mm - size * mm_per_unit).abs() <= 2.0 * cell, "{text}: {mm} mm, not {}", size * mm_per_unit);
        }
    }
}

/// The files opened, in order: what the app showed.
#[derive(Resource, Default)]
struct Shown(Vec<PathBuf>);

fn record_shown(mut opened: MessageReader<ModelOpened>, mut shown: ResMut<Shown>) {
    shown.0.extend(opened.read().map(|o| o.path.clone()));
}

/// A model of `boxes` cubes, in `dir`: large enough that reading it takes many frames.
fn many_boxes(dir: &std::path::Path, boxes: usize) -> PathBuf {
    let path = dir.join("boxes.obj");
    std::fs::write(&path, printready::cli::frames::boxes_obj(boxes)).unwrap();
    path
}

#[test]
fn a_model_being_opened_leaves_the_one_in_hand_until_it_is_ready_and_a_newer_request_or_a_failure_never_shows() {
    let mut app = create_app(asset("seesaw.obj"));
    app.init_resource::<Shown>().add_systems(Update, record_shown.after(AppSystems::Change));
    run_until_loaded(&mut app);
    let seesaw = app.world().resource::<CurrentModel>().model().clone();
    let dir = tempfile::tempdir().unwrap();
    let big = many_boxes(dir.path(), 40_000);

    // While the large file is read the seesaw stays, and the panel can say how far it is.
    app.world_mut().write_message(OpenModel(big.clone()));
    app.update();
    let (reading, _) = app.world().resource::<Loading>().progress().expect("it is being opened");
    assert_eq!(reading, big.as_path());
    assert_eq!(app.world().resource::<CurrentModel>().model(), &seesaw, "the model in hand is shown meanwhile");

    // A third file asked for before it is ready: the large one is never shown.
    let slide = copy_model(&asset("slide.obj"), &dir.path().join("slide.obj"));
    app.world_mut().write_message(OpenModel(slide.clone()));
    run_until_loaded(&mut app);
    assert_eq!(app.world().resource::<CurrentModel>().path(), slide.as_path());
    let shown = &app.world().resource::<Shown>().0;
    assert!(!shown.contains(&big), "the stopped load was shown: {shown:?}");

    // A file that cannot be read leaves the slide as it was.
    let slide_model = app.world().resource::<CurrentModel>().model().clone();
    let broken = dir.path().join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0\nf 1 2 3\n").unwrap();
    app.world_mut().write_message(OpenModel(broken));
    run_until_loaded(&mut app);
    assert!(matches!(app.world().resource::<LoadStatus>(), LoadStatus::Failed { .. }));
    assert_eq!(app.world().resource::<CurrentModel>().model(), &slide_model);
}

#[test]
fn the_cross_section_shows_the_plane_asked_for_last_and_never_an_older_one_after_a_newer() {
    let mut app = create_app(asset("thin-post.obj"));
    run_until_idle(&mut app);
    let mut shown = Vec::new();
    for along in [0.2, 0.4, 0.6, 0.8] {
        *app.world_mut().resource_mut::<CrossSection>() = CrossSection { shown: true, axis: 1, along };
        app.update();
        shown.extend(app.world().resource::<CutView>().plane.map(|p| p.along));
    }
    for _ in 0..500 {
        app.update();
        shown.extend(app.world().resource::<CutView>().plane.map(|p| p.along));
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(shown.windows(2).all(|w| w[0] <= w[1]), "an older plane after a newer one: {shown:?}");
    assert_eq!(shown.last(), Some(&0.8), "{shown:?}");
}

#[test]
fn the_surface_is_indexed_in_the_background_and_pointed_at_once_it_is() {
    let mut app = create_app(asset("seesaw.obj"));
    until_the_model_arrives(&mut app);
    // The frame the model arrives in builds no index: nothing can be pointed at yet.
    let placement = app.world().get_resource::<ModelPlacement>();
    assert!(placement.is_none_or(|p| p.surface.is_none()));
    run_until_loaded(&mut app);
    let placement = app.world().resource::<ModelPlacement>();
    let down = Ray3d::new(Vec3::new(0.0, 1.0, 0.0), Dir3::NEG_Y);
    let (at, _) = placement.pick(down).expect("the board is under the ray");
    assert!(at.y > 0.0 && at.y < 0.1, "{at}");
}
