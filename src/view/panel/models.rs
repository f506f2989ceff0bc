//! The Models window: the class's models newest first, each with its picture, its name, how long
//! ago it was saved and a mark per check once checked; a search box narrows a class of thirty to
//! the one a child names, and Blocks' own auto-saves wait, folded, below. A click (or the
//! controller's ray, in the headset's world panel; Tab and Enter from the keyboard) opens one.

use super::ModelsWindowOpen;
use super::pictures::Thumbnails;
use super::widgets::{GREEN, RED, how_long_ago};
use crate::model::current::CurrentModel;
use crate::model::library::Library;
use crate::model::load::OpenModel;
use crate::steps::step::Step;
use crate::text::lang::Texts;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};
use printready_core::io::library::{self, Entry, Verdicts};
use std::path::{Path, PathBuf};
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
    (mut search, starts_open): (ResMut<ModelSearch>, Res<ModelsWindowOpen>),
    mut thumbnails: ResMut<Thumbnails>,
    mut open: MessageWriter<OpenModel>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let open_path = current.as_ref().map(|c| c.path().to_path_buf());
    egui::Window::new(texts.get("models"))
        .anchor(egui::Align2::RIGHT_TOP, [-12.0, 12.0])
        .resizable(false)
        .default_open(starts_open.0)
        .show(&ctx, |ui| {
            let picture = |entry: &Entry| {
                let path = entry.thumbnail.as_ref()?;
                thumbnails.texture(&ctx, path, entry.modified)
            };
            let shown =
                Shown { found: &library.found, open: open_path.as_deref(), now: SystemTime::now(), texts: &texts };
            if let Some(file) = model_list(ui, &shown, &mut search.0, picture) {
                open.write(OpenModel(file));
            }
        });
    Ok(())
}

/// What the list shows.
struct Shown<'a> {
    found: &'a library::Library,
    /// The open model's file.
    open: Option<&'a Path>,
    now: SystemTime,
    texts: &'a Texts,
}

/// The search box, the models that match it and the auto-saves folded below; the file of the
/// one clicked, if it is not the open one. `picture` gives a model's picture once it has one.
fn model_list(
    ui: &mut egui::Ui,
    shown: &Shown,
    search: &mut String,
    mut picture: impl FnMut(&Entry) -> Option<egui::TextureId>,
) -> Option<PathBuf> {
    let (found, texts) = (shown.found, shown.texts);
    if found.models.is_empty() && found.autosaves.is_empty() {
        ui.label(texts.get("no_models"));
        return None;
    }
    ui.add(egui::TextEdit::singleline(search).hint_text(texts.get("models_search")).desired_width(260.0));
    let wanted = search.trim().to_lowercase();
    let matches = |entry: &&Entry| wanted.is_empty() || entry.name.to_lowercase().contains(&wanted);
    let mut clicked = None;
    let mut row = |ui: &mut egui::Ui, entry: &Entry| {
        let is_open = shown.open == Some(entry.file.as_path());
        if model_row(ui, entry, picture(entry), is_open, shown.now, texts).clicked() && !is_open {
            clicked = Some(entry.file.clone());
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
    clicked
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
        ui.add(egui::Button::selectable(is_open, label).min_size(egui::vec2(0.0, PICTURE)))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::text::lang::Language;
    use bevy_egui::egui::epaint::Shape;
    use printready_core::io::library::find_models;

    /// The class folder shipped in `assets/class/`, as the library finds it.
    fn class() -> library::Library {
        find_models(&[PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/class")])
    }

    /// Every picture a model with one shows, as the same stand-in texture.
    const PICTURE: egui::TextureId = egui::TextureId::User(7);

    /// What one frame of the list draws: each text with where it is, how many pictures, and the
    /// file clicked.
    struct Frame {
        texts: Vec<(String, egui::Pos2)>,
        pictures: usize,
        clicked: Option<PathBuf>,
    }

    /// The list of the class in `assets/class/` in `language`, drawn frame after frame.
    struct List {
        found: library::Library,
        texts: Texts,
        ctx: egui::Context,
        now: SystemTime,
    }

    impl List {
        fn new(language: Language) -> Self {
            List { found: class(), texts: Texts::of(language), ctx: egui::Context::default(), now: SystemTime::now() }
        }

        fn frame(&self, search: &mut String, events: Vec<egui::Event>) -> Frame {
            let shown = Shown { found: &self.found, open: None, now: self.now, texts: &self.texts };
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(600.0, 900.0))),
                events,
                ..default()
            };
            let mut clicked = None;
            let mut output = self.ctx.run_ui(input, |ui| {
                clicked = model_list(ui, &shown, search, |entry| entry.thumbnail.as_ref().map(|_| PICTURE));
            });
            // No renderer takes the font atlas.
            output.textures_delta.clear();
            let (mut texts, mut pictures) = (Vec::new(), 0);
            let mut shapes: Vec<Shape> = output.shapes.into_iter().map(|c| c.shape).collect();
            while let Some(shape) = shapes.pop() {
                match shape {
                    Shape::Vec(inner) => shapes.extend(inner),
                    Shape::Text(text) => texts.push((text.galley.text().to_owned(), text.pos)),
                    Shape::Rect(rect) if rect.brush.as_ref().is_some_and(|b| b.fill_texture_id == PICTURE) => {
                        pictures += 1
                    }
                    Shape::Mesh(mesh) if mesh.texture_id == PICTURE => pictures += 1,
                    _ => {}
                }
            }
            texts.sort_by(|a, b| a.1.y.total_cmp(&b.1.y));
            Frame { texts, pictures, clicked }
        }
    }

    #[test]
    fn the_list_shows_each_model_of_a_class_once_by_name_with_its_picture_and_opens_the_one_clicked() {
        let list = List::new(Language::En);
        let found = &list.found;
        let mut search = String::new();
        list.frame(&mut search, Vec::new());
        let drawn = list.frame(&mut search, Vec::new());
        let names: Vec<&str> = drawn.texts.iter().map(|(t, _)| t.lines().next().unwrap_or_default()).collect();
        for name in ["Seesaw", "Leaning tower", "Floating roof", "thin-wall.stl", "slide.gltf", "overhang.glb"] {
            assert_eq!(names.iter().filter(|n| **n == name).count(), 1, "{name} once in {names:?}");
        }
        assert!(!names.iter().any(|n| n.starts_with("model")), "no file of a save listed apart: {names:?}");
        assert!(names.contains(&"Blocks auto-saves"), "{names:?}");
        assert!(!names.iter().any(|n| n.starts_with("2026-12-15")), "the auto-saves folded: {names:?}");
        // Blocks' three thumbnails, and any picture printready rendered of the others here.
        let saves = found.models.iter().filter(|m| m.thumbnail.as_ref().is_some_and(|t| t.ends_with("thumbnail.png")));
        assert_eq!(saves.count(), 3);
        assert_eq!(drawn.pictures, found.models.iter().filter(|m| m.thumbnail.is_some()).count());

        // A click on the seesaw's row opens its save.
        let (_, at) = drawn.texts.iter().find(|(t, _)| t.starts_with("Seesaw")).unwrap();
        let at = *at + egui::vec2(4.0, 4.0);
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        list.frame(&mut search, vec![egui::Event::PointerMoved(at), button(true)]);
        let released = list.frame(&mut search, vec![button(false)]);
        let seesaw = found.models.iter().find(|m| m.name == "Seesaw").unwrap();
        assert_eq!(released.clicked.as_ref(), Some(&seesaw.file));
    }

    #[test]
    fn tab_and_enter_open_a_model_from_the_keyboard() {
        let list = List::new(Language::En);
        let mut search = String::new();
        let key = |key, pressed| egui::Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        };
        list.frame(&mut search, Vec::new());
        // The first Tab goes to the search box, the second to the first model.
        for _ in 0..2 {
            list.frame(&mut search, vec![key(egui::Key::Tab, true), key(egui::Key::Tab, false)]);
        }
        let entered = list.frame(&mut search, vec![key(egui::Key::Enter, true), key(egui::Key::Enter, false)]);
        assert_eq!(entered.clicked.as_ref(), Some(&list.found.models[0].file));
    }

    #[test]
    fn the_search_box_narrows_the_list_to_the_names_that_have_it() {
        let list = List::new(Language::Nl);
        let names = |search: &str| {
            let mut search = search.to_owned();
            list.frame(&mut search, Vec::new());
            let drawn = list.frame(&mut search, Vec::new());
            drawn.texts.into_iter().map(|(t, _)| t.lines().next().unwrap_or_default().to_owned()).collect::<Vec<_>>()
        };
        let tower = names("TOWER");
        assert!(tower.contains(&"Leaning tower".to_owned()) && !tower.contains(&"Seesaw".to_owned()), "{tower:?}");
        let none = names("dinosaur");
        assert!(none.contains(&list.texts.get("models_none_match")), "{none:?}");
    }
}
