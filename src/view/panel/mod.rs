//! The panels on the flat screen (and, in the headset, on the world panel): the steps' panel, the
//! class's models and the offer to restore an autosave. Hidden for `--picture`.

mod models;
mod pictures;
mod restore;
mod steps;
mod widgets;

use crate::view::picture::PictureOnly;
use bevy::prelude::*;
use bevy_egui::EguiPrimaryContextPass;

pub fn plugin(app: &mut App) {
    crate::third_party::egui::plugin(app);
    app.init_resource::<models::ModelSearch>()
        .init_resource::<ModelsWindowOpen>()
        .init_resource::<pictures::Thumbnails>()
        .add_systems(
            EguiPrimaryContextPass,
            (steps::show_panel, models::show_models, restore::show_restore_offer, restore::show_set_aside)
                .run_if(not(resource_exists::<PictureOnly>)),
        );
}

/// Whether the Models window is open at the start (it is folded otherwise).
#[derive(Resource, Default, Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelsWindowOpen(pub bool);
