//! The Models window: the class's models newest first, each with its picture, its name, how long
//! ago it was saved and a mark per check once checked; a search box narrows a class of thirty to
//! the one a child names, and Blocks' own auto-saves wait, folded, below. A click (or the
//! controller's ray, in the headset's world panel; Tab and Enter from the keyboard) opens one.

use super::widgets::{GREEN, RED, how_long_ago};
use crate::model::current::CurrentModel;
use crate::model::library::Library;
use crate::model::load::OpenModel;
use crate::steps::step::Step;
use crate::text::lang::Texts;
use crate::view::thumbnails::Thumbnails;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};
use printready_core::io::library::{Entry, Verdicts};
use std::time::SystemTime;

/// A row's picture, in points: big enough to tell two robots apart.
const PICTURE: f32 = 48.0;
/// The list's height before it scrolls, in points.
const LIST_HEIGHT: f32 = 420.0;

/// What the search box holds.
#[derive(Resource, Default, Debug, Clone, PartialEq, Eq)]
pub struct ModelSearch(pub String);

pub(super) fn show_models(
    mut contexts: EguiContexts,
    library: Res<Library>,
    current: Option<Res<CurrentModel>>,
    texts: Res<Texts>,
    mut search: ResMut<ModelSearch>,
    mut thumbnails: ResMut<Thumbnails>,
    mut open: MessageWriter<OpenModel>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let found = &library.found;
    let open_path = current.as_ref().map(|c| c.path().to_path_buf());
    let now = SystemTime::now();
    egui::Window::new(texts.get("models"))
        .anchor(egui::Align2::RIGHT_TOP, [-12.0, 12.0])
        .resizable(false)
        .default_open(false)
        .show(ctx, |ui| {
            if found.models.is_empty() && found.autosaves.is_empty() {
                ui.label(texts.get("no_models"));
                return;
            }
            ui.add(
                egui::TextEdit::singleline(&mut search.0).hint_text(texts.get("models_search")).desired_width(260.0),
            );
            let wanted = search.0.trim().to_lowercase();
            let matches = |entry: &&Entry| wanted.is_empty() || entry.name.to_lowercase().contains(&wanted);
            let mut row = |ui: &mut egui::Ui, entry: &Entry| {
                let is_open = open_path.as_deref() == Some(entry.file.as_path());
                let picture = entry.thumbnail.as_ref().and_then(|p| thumbnails.texture(ctx, p, entry.modified));
                if model_row(ui, entry, picture, is_open, now, &texts).clicked() && !is_open {
                    open.write(OpenModel(entry.file.clone()));
                }
            };
            egui::ScrollArea::vertical().max_height(LIST_HEIGHT).show(ui, |ui| {
                let listed: Vec<&Entry> = found.models.iter().filter(matches).collect();
                if listed.is_empty() && !found.models.is_empty() {
                    ui.label(texts.get("models_none_match"));
                }
                for entry in listed {
                    row(ui, entry);
                }
                let autosaves: Vec<&Entry> = found.autosaves.iter().filter(matches).collect();
                if !autosaves.is_empty() {
                    egui::CollapsingHeader::new(texts.get("models_autosaves")).default_open(false).show(ui, |ui| {
                        for entry in autosaves {
                            row(ui, entry);
                        }
                    });
                }
            });
        });
    Ok(())
}

/// One model: its picture (a grey square until there is one), its name over how long ago it was
/// saved, and its marks; the whole row is one button, selected when it is the open model.
fn model_row(
    ui: &mut egui::Ui,
    entry: &Entry,
    picture: Option<egui::TextureId>,
    is_open: bool,
    now: SystemTime,
    texts: &Texts,
) -> egui::Response {
    let age = how_long_ago(texts, now.duration_since(entry.modified).map_or(0, |d| d.as_secs() / 60));
    let mut label = egui::text::LayoutJob::default();
    label.append(&entry.name, 0.0, egui::TextFormat { font_id: egui::FontId::proportional(16.0), ..default() });
    label.append(&format!("\n{age}  "), 0.0, egui::TextFormat { color: egui::Color32::GRAY, ..default() });
    let marks = marks(entry.verdicts);
    for (mark, colour) in &marks {
        label.append(mark, 2.0, egui::TextFormat { color: *colour, ..default() });
    }
    let row = ui.horizontal(|ui| {
        let size = egui::vec2(PICTURE, PICTURE);
        match picture {
            Some(texture) => ui.add(egui::Image::new((texture, size)).corner_radius(4.0)),
            None => {
                let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
                ui.painter().rect_filled(rect, 4.0, egui::Color32::from_gray(70));
                response
            }
        };
        ui.add(egui::Button::selectable(is_open, label).min_size(egui::vec2(200.0, PICTURE)))
    });
    let said = match entry.verdicts {
        Some(verdicts) => Step::CHECKS
            .into_iter()
            .zip(approvals(verdicts))
            .map(|(step, approved)| format!("{}: {}", texts.get(step.text_key()), if approved { "✔" } else { "✖" }))
            .collect::<Vec<_>>()
            .join("\n"),
        None => texts.get("models_not_checked"),
    };
    row.inner.on_hover_text(format!("{}\n{said}", entry.file.display()))
}

fn approvals(v: Verdicts) -> [bool; 3] {
    [v.one_piece, v.stands, v.strong]
}

/// A mark per check, in the steps' order: ✔ green, ✖ red; nothing before the model is checked.
fn marks(verdicts: Option<Verdicts>) -> Vec<(&'static str, egui::Color32)> {
    verdicts.map_or_else(Vec::new, |v| {
        approvals(v).into_iter().map(|approved| if approved { ("✔", GREEN) } else { ("✖", RED) }).collect()
    })
}
