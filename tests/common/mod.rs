//! What the headless app tests share: the app without a window, the bundled models, and waiting
//! for the background analyses.

// Each test binary uses only some of these.
#![allow(dead_code)]

use bevy::prelude::*;
use printready::balance::{self, BalanceAnalysis};
use printready::browser::{self, Library};
use printready::connectedness::{self, ConnectednessAnalysis};
use printready::model::{self, ModelSource};
use printready::strength::{self, StrengthAnalysis};
use printready::suggestions::{self, SuggestionsAnalysis};
use printready::{cross_section, export, grab, history, stepper, tools};
use std::path::PathBuf;
use std::time::Duration;

/// The app without a window: what every plugin test starts from.
pub fn create_app(source: PathBuf) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default()))
        .init_asset::<Mesh>()
        .init_asset::<StandardMaterial>()
        .insert_resource(ModelSource(source))
        .add_plugins((model::plugin, connectedness::plugin, balance::plugin, strength::plugin))
        .add_plugins((suggestions::plugin, history::plugin, tools::plugin, stepper::plugin, export::plugin))
        .add_plugins((browser::plugin, cross_section::plugin, grab::plugin))
        .insert_resource(Library::every(Duration::from_millis(1)));
    app
}

pub fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models").join(name)
}

/// Updates until the analyses running in the background have finished, and one more frame has
/// started none (suggestions start once the three analyses are in); at most 20 s.
pub fn run_until_idle(app: &mut App) {
    run_until_idle_within(app, 20);
}

pub fn run_until_idle_within(app: &mut App, seconds: u64) {
    let mut idle_frames = 0;
    for _ in 0..seconds * 100 {
        app.update();
        let world = app.world();
        let busy = world.resource::<ConnectednessAnalysis>().busy()
            || world.resource::<BalanceAnalysis>().busy()
            || world.resource::<StrengthAnalysis>().busy()
            || world.resource::<SuggestionsAnalysis>().busy();
        idle_frames = if busy { 0 } else { idle_frames + 1 };
        if idle_frames == 2 {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("the analysis did not finish");
}
