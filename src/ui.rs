//! The ui plugin on the flat screen: a panel with the model's name and size, each analysis's
//! verdict in a line (saying while one is still running), the suggested fixes as buttons, the
//! tools, and undo and redo (also Ctrl+Z and Ctrl+Y).

use crate::balance::BalanceAnalysis;
use crate::connectedness::ConnectednessAnalysis;
use crate::history::{Corrections, Edit};
use crate::model::{CurrentModel, LoadStatus, Profile};
use crate::strength::StrengthAnalysis;
use crate::suggestions::SuggestionsAnalysis;
use crate::tools::Tool;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};

pub fn plugin(app: &mut App) {
    app.add_plugins(EguiPlugin::default())
        .add_systems(EguiPrimaryContextPass, show_panel)
        .add_systems(Update, undo_keys);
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

/// A step's line: a mark, its name and what it found.
fn step(ui: &mut egui::Ui, name: &str, verdict: Option<(bool, String)>) {
    ui.horizontal_wrapped(|ui| match verdict {
        Some((approved, text)) => {
            let (mark, colour) = if approved {
                ("✔", egui::Color32::from_rgb(60, 190, 80))
            } else {
                ("✖", egui::Color32::from_rgb(220, 60, 50))
            };
            ui.colored_label(colour, mark);
            ui.strong(name);
            ui.label(text);
        }
        None => {
            ui.spinner();
            ui.strong(name);
            ui.label("analysing…");
        }
    });
}

/// What the analyses of the current model say.
#[derive(SystemParam)]
struct Analyses<'w> {
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    strength: Res<'w, StrengthAnalysis>,
    suggestions: Res<'w, SuggestionsAnalysis>,
}

/// The corrections made, the tool in hand, and the way to ask for more.
#[derive(SystemParam)]
struct Editing<'w> {
    corrections: Res<'w, Corrections>,
    tool: ResMut<'w, Tool>,
    edits: MessageWriter<'w, Edit>,
}

fn show_panel(
    mut contexts: EguiContexts,
    current: Option<Res<CurrentModel>>,
    status: Res<LoadStatus>,
    profile: Res<Profile>,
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
                ui.colored_label(
                    egui::Color32::from_rgb(220, 60, 50),
                    format!("{} cannot be read: {message}", path.display()),
                );
            }
            let Some(current) = current else { return };
            let name = current.path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            let (lo, hi) = current.model.file_bounds();
            let size = (hi - lo) * current.model.print_scale(profile.0.target_size_mm);
            ui.heading(name);
            ui.label(format!(
                "{} triangles, {:.0} x {:.0} x {:.0} mm",
                current.model.triangles.len(),
                size.x,
                size.y,
                size.z
            ));
            ui.separator();
            let revision = current.revision;
            let Analyses { connectedness, balance, strength, suggestions } = &analyses;
            let Editing { corrections, tool, edits } = &mut editing;
            step(ui, "Connected", connectedness.current(revision).map(|c| (c.approved, c.summary())));
            let min_angle = profile.0.min_tip_angle_deg;
            step(ui, "Balanced", balance.current(revision).map(|b| (b.approved, b.summary(min_angle))));
            step(ui, "Strong", strength.current(revision).map(|s| (s.approved, s.summary())));

            match suggestions.current(revision) {
                Some(offered) if !offered.is_empty() => {
                    ui.separator();
                    ui.strong("Fix it");
                    for suggestion in offered {
                        if ui.button(&suggestion.reason).clicked() {
                            edits.write(Edit::Apply(suggestion.correction.clone()));
                        }
                    }
                }
                Some(_) => {}
                None if suggestions.busy() => {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        ui.label("looking for fixes…");
                    });
                }
                None => {}
            }

            ui.separator();
            ui.horizontal(|ui| {
                ui.label("Tool:");
                ui.selectable_value(&mut **tool, Tool::Strut, "Strut")
                    .on_hover_text("press on the model, drag to where the strut should end, let go");
                ui.selectable_value(&mut **tool, Tool::Thicken, "Thicken")
                    .on_hover_text("hold the button on a thin place: the longer, the thicker");
                ui.selectable_value(&mut **tool, Tool::Delete, "Delete piece")
                    .on_hover_text("click a piece to remove it");
            });
            ui.horizontal(|ui| {
                if ui.add_enabled(corrections.history.can_undo(), egui::Button::new("⟲ Undo")).clicked() {
                    edits.write(Edit::Undo);
                }
                if ui.add_enabled(corrections.history.can_redo(), egui::Button::new("⟳ Redo")).clicked() {
                    edits.write(Edit::Redo);
                }
            });
            if let Some(refused) = &corrections.refused {
                ui.colored_label(egui::Color32::from_rgb(220, 60, 50), format!("That did not work: {refused}"));
            }
        });
    Ok(())
}
