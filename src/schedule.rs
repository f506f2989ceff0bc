//! The order of a frame's work, declared once: devices and panels ask for changes, the model is
//! opened or corrected, the step follows (a model just opened starts at its step), analyses start
//! on what changed and take their results, then it is shown.

use bevy::prelude::*;

#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AppSystems {
    Input,
    Change,
    Step,
    Analyse,
    Show,
}

pub(super) fn plugin(app: &mut App) {
    app.configure_sets(
        Update,
        (AppSystems::Input, AppSystems::Change, AppSystems::Step, AppSystems::Analyse, AppSystems::Show).chain(),
    );
}
