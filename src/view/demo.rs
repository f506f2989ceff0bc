//! The open day's demo (`printready --demo FOLDER`): on a flat screen, the models in the folder one
//! after another, each shown at every step its checks let it reach, each step's view and verdict
//! a few seconds, and let go in the balance test to stand or fall; after the last model, the first
//! again. A key, a click, the wheel or the mouse moved hands the app to the visitor; a minute
//! without any starts the demo again from the first model. A print saved in the demo goes to the
//! temporary folder, so nothing but the autosave is written beside the visitors' files.

use crate::input::desk::Desk;
use crate::model::current::CurrentModel;
use crate::model::load::{LoadStatus, OpenModel};
use crate::palette;
use crate::schedule::AppSystems;
use crate::steps::balance::simulation::{Fall, Simulate, Start};
use crate::steps::export::PrintFolder;
use crate::steps::gate::{GoTo, Verdicts};
use crate::steps::kept::KeepBesideModels;
use crate::steps::step::Step;
use crate::text::lang::Texts;
use bevy::prelude::*;
use std::path::{Path, PathBuf};

pub fn plugin(app: &mut App) {
    // Nothing is written beside the models shown: prints go to a folder of the demo's own.
    app.init_resource::<DemoPace>()
        .insert_resource(PrintFolder(std::env::temp_dir().join("printready-demo")))
        .insert_resource(KeepBesideModels(false))
        .add_systems(Startup, show_banner)
        .add_systems(Update, (notice_visitor, play).chain().in_set(AppSystems::Input))
        .add_systems(Update, hide_banner_for_visitors.in_set(AppSystems::Show));
}

/// The models in `folder` the demo shows, by name: its OBJ files.
pub fn demo_models(folder: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let mut models: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext.eq_ignore_ascii_case("obj")) && path.is_file())
        .collect();
    models.sort();
    if models.is_empty() {
        return Err(format!("{}: no .obj models to show", folder.display()));
    }
    Ok(models)
}

/// How long the demo shows each step, how long it watches a fall at most, and how long it waits
/// for a visitor who has stopped before it starts again.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct DemoPace {
    pub step_s: f32,
    pub fall_s: f32,
    pub idle_s: f32,
}

impl Default for DemoPace {
    fn default() -> Self {
        DemoPace { step_s: 5.0, fall_s: 10.0, idle_s: 60.0 }
    }
}

/// The demo: its models and where it is.
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct Demo {
    models: Vec<PathBuf>,
    /// The model shown, an index into `models`.
    pub shown: usize,
    pub stage: Stage,
    /// When the stage began, in seconds of the app's clock.
    since: f32,
}

/// What the demo is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stage {
    /// Waiting for the model to open.
    Opening,
    /// Showing a step's view and verdict.
    Showing(Step),
    /// Watching the model fall (or stand) in the balance test.
    Falling,
    /// A visitor has the app; the last input they gave, in seconds of the app's clock.
    Visitor { last_input: f32 },
}

impl Demo {
    /// The demo of `models`, opening the first (the app opens it at the start).
    pub fn new(models: Vec<PathBuf>) -> Demo {
        Demo { models, shown: 0, stage: Stage::Opening, since: 0.0 }
    }

    /// The first model the demo shows.
    pub fn first(&self) -> &Path {
        &self.models[0]
    }

    fn to(&mut self, stage: Stage, now: f32) {
        self.stage = stage;
        self.since = now;
    }
}

/// The line across the top that invites a visitor to take over.
#[derive(Component)]
struct Banner;

fn show_banner(t: Res<Texts>, mut commands: Commands) {
    commands
        .spawn((
            Banner,
            // At the bottom: the panels are drawn over the top of the window.
            Node {
                position_type: PositionType::Absolute,
                width: Val::Percent(100.0),
                bottom: Val::Px(8.0),
                ..default()
            },
        ))
        .with_children(|line| {
            line.spawn((
                Node { margin: UiRect::horizontal(Val::Auto), padding: UiRect::all(Val::Px(8.0)), ..default() },
                BackgroundColor(palette::LEGEND_BACKGROUND),
                Text::new(t.get("demo_banner")),
                TextFont { font_size: FontSize::Px(20.0), ..default() },
            ));
        });
}

fn hide_banner_for_visitors(demo: Res<Demo>, mut banners: Query<&mut Visibility, With<Banner>>) {
    let shown = if matches!(demo.stage, Stage::Visitor { .. }) { Visibility::Hidden } else { Visibility::Inherited };
    for mut banner in &mut banners {
        banner.set_if_neq(shown);
    }
}

fn notice_visitor(desk: Desk, time: Res<Time>, demo: Option<ResMut<Demo>>) {
    if let Some(mut demo) = demo
        && desk.gave_input()
    {
        let now = time.elapsed_secs();
        if !matches!(demo.stage, Stage::Visitor { .. }) {
            info!("demo: a visitor has the app");
        }
        demo.to(Stage::Visitor { last_input: now }, now);
    }
}

/// The demo's next move, when the time for it has come.
#[allow(clippy::too_many_arguments)]
fn play(
    demo: Option<ResMut<Demo>>,
    (time, pace): (Res<Time>, Res<DemoPace>),
    (current, status): (Option<Res<CurrentModel>>, Res<LoadStatus>),
    verdicts: Verdicts,
    step: Res<Step>,
    fall: Option<Res<Fall>>,
    mut open: MessageWriter<OpenModel>,
    mut go_to: MessageWriter<GoTo>,
    mut simulate: MessageWriter<Simulate>,
) {
    let Some(mut demo) = demo else { return };
    let now = time.elapsed_secs();
    let waited = now - demo.since;
    let mut next_model = |demo: &mut Demo, index: usize| {
        let index = index % demo.models.len();
        demo.shown = index;
        open.write(OpenModel(demo.models[index].clone()));
        demo.to(Stage::Opening, now);
    };
    match demo.stage {
        Stage::Visitor { last_input } => {
            if now - last_input >= pace.idle_s {
                info!("demo: no one for {:.0} s, starting again", pace.idle_s);
                next_model(&mut demo, 0);
            }
        }
        Stage::Opening => {
            let opened = current.as_ref().is_some_and(|c| c.path() == demo.models[demo.shown]);
            if opened && verdicts.of(Step::Import).is_some() {
                go_to.write(GoTo(Step::Import));
                demo.to(Stage::Showing(Step::Import), now);
            } else if matches!(*status, LoadStatus::Failed { .. }) && waited >= pace.step_s {
                // A file that cannot be read: its message shown for a step's time, then the next.
                let shown = demo.shown;
                next_model(&mut demo, shown + 1);
            }
        }
        Stage::Showing(showing) => {
            let Some(approved) = verdicts.of(showing) else { return };
            if *step != showing || waited < pace.step_s {
                return;
            }
            match (showing, showing.next()) {
                (Step::Balance, _) => {
                    simulate.write(Simulate::Start(Start::Upright));
                    demo.to(Stage::Falling, now);
                }
                (_, Some(following)) if approved => {
                    go_to.write(GoTo(following));
                    demo.to(Stage::Showing(following), now);
                }
                _ => {
                    let shown = demo.shown;
                    next_model(&mut demo, shown + 1);
                }
            }
        }
        Stage::Falling => {
            let at_rest = fall.is_some_and(|f| f.rest_seconds().is_some());
            if (at_rest && waited >= pace.step_s) || waited >= pace.fall_s {
                if verdicts.of(Step::Balance) == Some(true) {
                    go_to.write(GoTo(Step::Strength));
                    demo.to(Stage::Showing(Step::Strength), now);
                } else {
                    let shown = demo.shown;
                    next_model(&mut demo, shown + 1);
                }
            }
        }
    }
}
