//! The Models window: the newest models of the class, a click opens one.

use super::widgets::{file_name, how_long_ago};
use crate::model::current::CurrentModel;
use crate::model::library::Library;
use crate::model::load::OpenModel;
use crate::text::lang::Texts;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

/// How many of the newest models the window lists.
const MODELS_LISTED: usize = 15;

pub(super) fn show_models(
    mut contexts: EguiContexts,
    library: Res<Library>,
    current: Option<Res<CurrentModel>>,
    texts: Res<Texts>,
    mut open: MessageWriter<OpenModel>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Window::new(texts.get("models"))
        .anchor(egui::Align2::RIGHT_TOP, [-12.0, 12.0])
        .resizable(false)
        .default_open(false)
        .show(ctx, |ui| {
            if library.files.is_empty() {
                ui.label(texts.get("no_models"));
            }
            let now = std::time::SystemTime::now();
            for file in library.files.iter().take(MODELS_LISTED) {
                let folder = file.path.parent().map_or_else(String::new, file_name);
                let age = how_long_ago(&texts, now.duration_since(file.modified).map_or(0, |d| d.as_secs() / 60));
                let is_open = current.as_ref().is_some_and(|c| c.path() == file.path);
                let button = egui::Button::selectable(is_open, format!("{folder}/{}  ({age})", file_name(&file.path)));
                if ui.add(button).on_hover_text(file.path.display().to_string()).clicked() && !is_open {
                    open.write(OpenModel(file.path.clone()));
                }
            }
        });
    Ok(())
}
