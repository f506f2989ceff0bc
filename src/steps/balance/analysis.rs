//! On every [`ModelChanged`] the core's balance analysis runs in the background, with the
//! thesis's surface estimate, which needs no solid, as a first look while it runs.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::schedule::AppSystems;
use crate::steps::step::{Step, analysed_at};
use bevy::prelude::*;
use printready_core::analysis::balance::{self, Balance, FirstLook};

pub type BalanceAnalysis = Background<Balance>;
pub type BalanceFirstLook = Background<FirstLook>;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<BalanceAnalysis>().init_resource::<BalanceFirstLook>().add_systems(
        Update,
        (start_analysis.run_if(on_message::<ModelChanged>.and_then(analysed_at(Step::Balance))), finish_analysis)
            .chain()
            .in_set(AppSystems::Analyse),
    );
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<BalanceAnalysis>,
    mut first_look: ResMut<BalanceFirstLook>,
) {
    let (model, profile_now) = (current.shared(), profile.0.clone());
    first_look.start(current.revision(), *threads, move || balance::first_look(&model, &profile_now));
    analysis.start_on(&current, &profile.0, *threads, balance::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<BalanceAnalysis>,
    mut first_look: ResMut<BalanceFirstLook>,
) {
    let revision = current.map(|c| c.revision());
    first_look.finish(revision);
    analysis.finish(revision);
}
