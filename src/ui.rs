//! The ui plugin on the flat screen: a panel with the model's name and size, the five steps (each
//! marked approved, rejected or still being analysed), the current step's verdict in plain words
//! with its suggested fixes as buttons and the way on, the tools, undo and redo (also Ctrl+Z and
//! Ctrl+Y), and for the teacher an "export anyway".

use crate::balance::BalanceAnalysis;
use crate::browser::Library;
use crate::connectedness::ConnectednessAnalysis;
use crate::cross_section::{CrossSection, CutView};
use crate::export::{ExportPrint, PrintExport, print_path};
use crate::history::{Corrections, Edit};
use crate::model::{AppSystems, CurrentModel, LoadStatus, OpenModel, Profile};
use crate::stepper::{GoTo, Step, Verdicts};
use crate::strength::StrengthAnalysis;
use crate::suggestions::SuggestionsAnalysis;
use crate::tools::{Draft, FlattenPercent, PedestalHeight, Tool};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use printready_core::suggestions::Concern;

pub fn plugin(app: &mut App) {
    app.add_plugins(EguiPlugin::default())
        .add_systems(EguiPrimaryContextPass, (show_panel, show_models))
        .add_systems(Update, undo_keys.in_set(AppSystems::Input));
}

fn undo_keys(keys: Res<ButtonInput<KeyCode>>, mut edits: MessageWriter<Edit>) {
    let control = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    if control && keys.just_pressed(KeyCode::KeyZ) {
        edits.write(if shift { Edit::Redo } else { Edit::Undo });
    } else if control && keys.just_pressed(KeyCode::KeyY) {
        edits.write(Edit::Redo);
    }
}

const GREEN: egui::Color32 = egui::Color32::from_rgb(60, 190, 80);
const RED: egui::Color32 = egui::Color32::from_rgb(220, 60, 50);

/// A mark for a verdict: approved, rejected, or a spinner while it is worked out.
fn mark(ui: &mut egui::Ui, verdict: Option<bool>) {
    match verdict {
        Some(true) => ui.colored_label(GREEN, "✔"),
        Some(false) => ui.colored_label(RED, "✖"),
        None => ui.spinner(),
    };
}

/// What the analyses of the current model say.
#[derive(SystemParam)]
struct Analyses<'w> {
    profile: Res<'w, Profile>,
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    strength: Res<'w, StrengthAnalysis>,
    suggestions: Res<'w, SuggestionsAnalysis>,
    cut: Res<'w, CutView>,
}

impl Analyses<'_> {
    /// The step's verdict in words, once its analysis is in.
    fn summary(&self, step: Step, revision: u64) -> Option<String> {
        match step {
            Step::Connectedness => self.connectedness.current(revision).map(|c| c.summary()),
            Step::Balance => self.balance.current(revision).map(|b| b.summary(self.profile.0.min_tip_angle_deg)),
            Step::Strength => self.strength.current(revision).map(|s| s.summary()),
            Step::Import | Step::Export => None,
        }
    }
}

/// The corrections made, the tool in hand, and the ways to ask for more.
#[derive(SystemParam)]
struct Editing<'w> {
    corrections: Res<'w, Corrections>,
    tool: ResMut<'w, Tool>,
    edits: MessageWriter<'w, Edit>,
    steps: MessageWriter<'w, GoTo>,
    exports: MessageWriter<'w, ExportPrint>,
    export: Res<'w, PrintExport>,
    pedestal: ResMut<'w, PedestalHeight>,
    flatten: ResMut<'w, FlattenPercent>,
    draft: Res<'w, Draft>,
    plane: ResMut<'w, CrossSection>,
}

fn show_panel(
    mut contexts: EguiContexts,
    current: Option<Res<CurrentModel>>,
    status: Res<LoadStatus>,
    step: Res<Step>,
    verdicts: Verdicts,
    analyses: Analyses,
    mut editing: Editing,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Window::new("printready")
        .anchor(egui::Align2::LEFT_TOP, [12.0, 12.0])
        .resizable(false)
        .collapsible(false)
        .default_width(340.0)
        .show(ctx, |ui| {
            if let LoadStatus::Failed { path, message } = &*status {
                ui.colored_label(RED, format!("{} cannot be read: {message}", path.display()));
            }
            let Some(current) = current else { return };
            let name = current.path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            let (lo, hi) = current.model.file_bounds();
            let size = (hi - lo) * current.model.print_scale(analyses.profile.0.target_size_mm);
            ui.heading(name);
            ui.label(format!(
                "{} triangles, {:.0} x {:.0} x {:.0} mm (grid squares are 10 mm)",
                current.model.triangles.len(),
                size.x,
                size.y,
                size.z
            ));
            ui.separator();
            for (number, s) in Step::ALL.into_iter().enumerate() {
                ui.horizontal(|ui| {
                    if s == Step::Export {
                        ui.label("  ");
                    } else {
                        mark(ui, verdicts.of(s));
                    }
                    let open = s <= *step || verdicts.open(s);
                    let label = format!("{}. {}", number + 1, s.name());
                    if ui.add_enabled(open, egui::Button::selectable(s == *step, label)).clicked() {
                        editing.steps.write(GoTo(s));
                    }
                });
            }
            ui.separator();
            let revision = current.revision;
            match *step {
                Step::Import => {
                    ui.label(match verdicts.of(Step::Import) {
                        Some(true) => "Your model is in. Next we check that it prints in one piece.",
                        _ => "Open a model to begin.",
                    });
                }
                Step::Export => export_step(ui, &current, &mut editing),
                analysed => {
                    ui.horizontal_wrapped(|ui| {
                        mark(ui, verdicts.of(analysed));
                        ui.label(analyses.summary(analysed, revision).unwrap_or_else(|| "checking…".to_owned()));
                    });
                    fixes(ui, analysed, revision, &analyses, &mut editing);
                    if analysed == Step::Balance {
                        foot(ui, &mut editing);
                    }
                    if analysed == Step::Strength {
                        look_inside(ui, revision, &analyses, &mut editing);
                    }
                    tools(ui, &mut editing);
                }
            }
            if let Some(next) = step.next() {
                ui.add_space(6.0);
                let button = egui::Button::new(format!("Next: {} ▶", next.name()));
                if ui.add_enabled(verdicts.of(*step) == Some(true), button).clicked() {
                    editing.steps.write(GoTo(next));
                }
            }
            if *step != Step::Export && !verdicts.open(Step::Export) {
                ui.separator();
                ui.collapsing("For the teacher", |ui| {
                    ui.colored_label(
                        RED,
                        "The checks reject this model: the print may come out in pieces, fall over or break.",
                    );
                    if ui.button("Export anyway").clicked() {
                        editing.exports.write(ExportPrint);
                    }
                    export_result(ui, &current, &editing);
                });
            }
        });
    Ok(())
}

/// How many of the newest models the browser lists.
const MODELS_LISTED: usize = 15;

/// The browser's window: the newest models of the class, a click opens one.
fn show_models(
    mut contexts: EguiContexts,
    library: Res<Library>,
    current: Option<Res<CurrentModel>>,
    mut open: MessageWriter<OpenModel>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Window::new("Models")
        .anchor(egui::Align2::RIGHT_TOP, [-12.0, 12.0])
        .resizable(false)
        .default_open(false)
        .show(ctx, |ui| {
            if library.files.is_empty() {
                ui.label(
                    "No models found: open one with printready MODEL, or name the class's folder with --models DIR.",
                );
            }
            let now = std::time::SystemTime::now();
            for file in library.files.iter().take(MODELS_LISTED) {
                let name = file.path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                let folder = file
                    .path
                    .parent()
                    .and_then(|p| p.file_name())
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                let minutes = now.duration_since(file.modified).map_or(0, |d| d.as_secs() / 60);
                let age = match minutes {
                    0 => "just now".to_owned(),
                    m if m < 120 => format!("{m} min ago"),
                    m if m < 48 * 60 => format!("{} hours ago", m / 60),
                    m => format!("{} days ago", m / (24 * 60)),
                };
                let is_open = current.as_ref().is_some_and(|c| c.path == file.path);
                let button = egui::Button::selectable(is_open, format!("{folder}/{name}  ({age})"));
                if ui.add(button).on_hover_text(file.path.display().to_string()).clicked() && !is_open {
                    open.write(OpenModel(file.path.clone()));
                }
            }
        });
    Ok(())
}

/// The current step's suggested fixes as buttons, or a spinner while they are worked out.
fn fixes(ui: &mut egui::Ui, step: Step, revision: u64, analyses: &Analyses, editing: &mut Editing) {
    let concern = match step {
        Step::Connectedness => Concern::Connectedness,
        Step::Balance => Concern::Balance,
        _ => Concern::Strength,
    };
    match analyses.suggestions.current(revision) {
        Some(offered) => {
            let offered: Vec<_> = offered.iter().filter(|s| s.concern == concern).collect();
            if !offered.is_empty() {
                ui.strong("Fix it");
            }
            for suggestion in offered {
                if ui.button(&suggestion.reason).clicked() {
                    editing.edits.write(Edit::Apply(suggestion.correction.clone()));
                }
            }
        }
        None if analyses.suggestions.busy() => {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label("looking for fixes…");
            });
        }
        None => {}
    }
}

/// Sliders for a pedestal and for flattening the foot, the model shown with them as they move.
fn foot(ui: &mut egui::Ui, editing: &mut Editing) {
    ui.separator();
    ui.strong("Give it a foot");
    let mut height = editing.pedestal.0;
    ui.horizontal(|ui| {
        ui.add(egui::Slider::new(&mut height, 0.0..=30.0).suffix(" mm").text("pedestal"));
    });
    if height != editing.pedestal.0 {
        editing.pedestal.0 = height;
    }
    let mut percent = editing.flatten.0;
    ui.horizontal(|ui| {
        ui.add(egui::Slider::new(&mut percent, 0.0..=50.0).suffix(" %").text("flatten the bottom"));
    });
    if percent != editing.flatten.0 {
        editing.flatten.0 = percent;
    }
    if let Some(correction) = editing.draft.0.clone()
        && ui.button("Make it so").clicked()
    {
        editing.edits.write(Edit::Apply(correction));
        editing.pedestal.0 = 0.0;
        editing.flatten.0 = 0.0;
    }
}

/// The cross-section viewer: which way to cut, where, and what the cut shows.
fn look_inside(ui: &mut egui::Ui, revision: u64, analyses: &Analyses, editing: &mut Editing) {
    ui.separator();
    let mut plane = *editing.plane;
    ui.checkbox(&mut plane.shown, "Look inside: cut the model");
    if plane.shown {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut plane.axis, 1, "flat");
            ui.selectable_value(&mut plane.axis, 0, "side to side");
            ui.selectable_value(&mut plane.axis, 2, "front to back");
        });
        ui.add(egui::Slider::new(&mut plane.along, 0.0..=1.0).show_value(false).text("where"));
        if let Some((_, section)) = analyses.cut.section.as_ref().filter(|(r, _)| *r == revision) {
            let holds = match analyses.cut.safety_factor {
                Some(f) if f >= 1.0 => format!("near here it holds {f:.1} times what a drop puts on it"),
                Some(f) => format!("near here it holds only {:.0}% of what a drop puts on it", f * 100.0),
                None => "nothing hangs on a cut this way".to_owned(),
            };
            ui.label(format!("The cut is {:.0} mm² of plastic; {holds}.", section.area()));
        }
    }
    if plane != *editing.plane {
        *editing.plane = plane;
    }
}

fn tools(ui: &mut egui::Ui, editing: &mut Editing) {
    ui.separator();
    ui.horizontal(|ui| {
        ui.label("Tool:");
        let tool = &mut *editing.tool;
        ui.selectable_value(tool, Tool::Strut, "Strut")
            .on_hover_text("press on the model, drag to where the strut should end, let go");
        ui.selectable_value(tool, Tool::Thicken, "Thicken")
            .on_hover_text("hold the button on a thin place: the longer, the thicker");
        ui.selectable_value(tool, Tool::Delete, "Delete piece").on_hover_text("click a piece to remove it");
    });
    ui.horizontal(|ui| {
        let history = &editing.corrections.history;
        if ui.add_enabled(history.can_undo(), egui::Button::new("⟲ Undo")).clicked() {
            editing.edits.write(Edit::Undo);
        }
        if ui.add_enabled(history.can_redo(), egui::Button::new("⟳ Redo")).clicked() {
            editing.edits.write(Edit::Redo);
        }
    });
    if let Some(refused) = &editing.corrections.refused {
        ui.colored_label(RED, format!("That did not work: {refused}"));
    }
}

fn export_step(ui: &mut egui::Ui, current: &CurrentModel, editing: &mut Editing) {
    ui.label("Every check is happy: your model is ready to print.");
    let file = print_path(&current.path);
    let name = file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    if ui.button(format!("Save {name} for the printer")).clicked() {
        editing.exports.write(ExportPrint);
    }
    export_result(ui, current, editing);
}

/// What the last export of this revision did, or a spinner while it runs.
fn export_result(ui: &mut egui::Ui, current: &CurrentModel, editing: &Editing) {
    if editing.export.busy() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("saving…");
        });
    }
    match editing.export.current(current.revision) {
        Some(Ok(done)) => {
            let folder = done.files[0].parent().map_or_else(String::new, |p| p.display().to_string());
            let name = done.files[0].file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            ui.colored_label(GREEN, format!("Saved {name} in {folder}"));
            for repair in done.repairs.sentences() {
                ui.label(format!("(it {repair})"));
            }
        }
        Some(Err(message)) => {
            ui.colored_label(RED, format!("Not saved: {message}"));
        }
        None => {}
    }
}
