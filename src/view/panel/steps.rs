//! The steps' panel: the model's name and size, the five steps (each marked approved, rejected or
//! still being analysed), the current step's verdict in plain words with its suggested fixes as
//! buttons and the way on, the tools, undo and redo, and for the teacher an "export anyway".

use super::widgets::{GREEN, RED, file_name, mark};
use crate::editing::history::{Corrections, Edit};
use crate::editing::tools::draft::Draft;
use crate::editing::tools::flatten_ground::FlattenPercent;
use crate::editing::tools::gesture::Tool;
use crate::editing::tools::pedestal::PedestalHeight;
use crate::model::current::{CurrentModel, Profile};
use crate::model::load::{LoadStage, LoadStatus, Loading};
use crate::steps::balance::analysis::{BalanceAnalysis, BalanceFirstLook};
use crate::steps::balance::simulation::{Dropping, Fall, Simulate, Start};
use crate::steps::connectedness::{ConnectednessAnalysis, ConnectednessFirstLook, PointedPiece};
use crate::steps::export::{ExportPrint, PrintExport, print_name};
use crate::steps::gate::{GoTo, Verdicts};
use crate::steps::step::Step;
use crate::steps::strength::analysis::{StrengthAnalysis, StrengthFirstLook};
use crate::steps::strength::cross_section::{CrossSection, CutView};
use crate::steps::suggestions::SuggestionsAnalysis;
use crate::text::lang::{Texts, figure};
use crate::text::words::{Medium, OnModel};
use crate::text::{problems, summary, words};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};
use printready_core::edit::suggestions::{Aim, Concern};

/// The most height the fixes' buttons take before they scroll, in egui points: five or six.
const FIXES_HEIGHT: f32 = 230.0;

/// What the analyses of the current model say.
#[derive(SystemParam)]
pub(super) struct Analyses<'w> {
    profile: Res<'w, Profile>,
    connectedness: Res<'w, ConnectednessAnalysis>,
    connectedness_first: Res<'w, ConnectednessFirstLook>,
    balance: Res<'w, BalanceAnalysis>,
    balance_first: Res<'w, BalanceFirstLook>,
    strength_first: Res<'w, StrengthFirstLook>,
    strength: Res<'w, StrengthAnalysis>,
    suggestions: Res<'w, SuggestionsAnalysis>,
    cut: Res<'w, CutView>,
    texts: Res<'w, Texts>,
}

impl Analyses<'_> {
    /// What the analyses that need no solid say while the whole one runs.
    fn first_look(&self, step: Step, revision: u64) -> Option<String> {
        let t = &self.texts;
        match step {
            Step::Connectedness => self
                .connectedness_first
                .current(revision)
                .map(|a| t.fill("seems_pieces", &[("pieces", a.groups.max(1).into())])),
            Step::Balance => self
                .balance_first
                .current(revision)
                .map(|b| t.get(if b.approved { "seems_to_stand" } else { "seems_to_fall" })),
            Step::Strength => self
                .strength_first
                .current(revision)
                .map(|s| format!("{} {}", words::strength(t, s, Medium::Coloured), t.get("checking_strength"))),
            _ => None,
        }
    }

    /// The step's verdict in a child's words, once its analysis is in.
    fn verdict(&self, step: Step, revision: u64) -> Option<String> {
        let t = &self.texts;
        match step {
            Step::Connectedness => {
                self.connectedness.current(revision).map(|c| words::connectedness(t, c, Medium::Coloured))
            }
            Step::Balance => self.balance.current(revision).map(|b| words::balance(t, b, Medium::Coloured)),
            Step::Strength => self.strength.current(revision).map(|s| words::strength(t, s, Medium::Coloured)),
            Step::Import | Step::Export => None,
        }
    }
}

/// The corrections made, the tool in hand, and the ways to ask for more.
#[derive(SystemParam)]
pub(super) struct Editing<'w> {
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
    fall: Option<Res<'w, Fall>>,
    dropping: Res<'w, Dropping>,
    simulate: MessageWriter<'w, Simulate>,
    pointed: ResMut<'w, PointedPiece>,
}

pub(super) fn show_panel(
    mut contexts: EguiContexts,
    current: Option<Res<CurrentModel>>,
    (status, loading): (Res<LoadStatus>, Res<Loading>),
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
            let t = &analyses.texts;
            if let Some((path, stage)) = loading.progress() {
                let file = || ("file", file_name(path).into());
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label(match stage {
                        LoadStage::Reading(share) => {
                            t.fill("loading_reading", &[file(), ("percent", figure(f64::from(share) * 100.0, 0))])
                        }
                        LoadStage::Building => t.fill("loading_building", &[file()]),
                    });
                });
            }
            if let LoadStatus::Failed { path, error } = &*status {
                let file = path.display().to_string();
                ui.colored_label(
                    RED,
                    t.fill("cannot_read", &[("file", file.into()), ("why", problems::load_error(t, error).into())]),
                );
            }
            let Some(current) = current else { return };
            model_heading(ui, &current, &analyses);
            ui.separator();
            step_list(ui, *step, &verdicts, t, &mut editing);
            ui.separator();
            step_body(ui, *step, &current, &verdicts, &analyses, &mut editing);
            if let Some(next) = step.next() {
                ui.add_space(6.0);
                let button = egui::Button::new(t.fill("next", &[("step", t.get(next.text_key()).into())]));
                if ui.add_enabled(verdicts.of(*step) == Some(true), button).clicked() {
                    editing.steps.write(GoTo(next));
                }
            }
            if *step != Step::Export && !verdicts.open(Step::Export) {
                ui.separator();
                for_the_teacher(ui, &current, t, &mut editing);
            }
        });
    Ok(())
}

/// The model's name, its size at print scale, and which analyses are still running.
fn model_heading(ui: &mut egui::Ui, current: &CurrentModel, analyses: &Analyses) {
    let t = &analyses.texts;
    let model = current.model();
    let (lo, hi) = current.file_bounds();
    let size = (hi - lo) * model.print_scale(analyses.profile.0.target_size_mm);
    ui.heading(file_name(current.path()));
    let whole = |x: f64| figure(x, 0);
    ui.label(t.fill(
        "size",
        &[
            ("triangles", model.triangles.len().into()),
            ("x_mm", whole(size.x)),
            ("y_mm", whole(size.y)),
            ("z_mm", whole(size.z)),
        ],
    ));
    let busy: Vec<String> = [
        (Step::Connectedness, analyses.connectedness.busy()),
        (Step::Balance, analyses.balance.busy()),
        (Step::Strength, analyses.strength.busy()),
    ]
    .into_iter()
    .filter(|(_, busy)| *busy)
    .map(|(s, _)| t.get(s.text_key()))
    .collect();
    if !busy.is_empty() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(t.fill("working_on", &[("steps", busy.join(", ").into())]));
        });
    }
}

/// The five steps, each marked with its verdict; a click goes to one that is open.
fn step_list(ui: &mut egui::Ui, at: Step, verdicts: &Verdicts, t: &Texts, editing: &mut Editing) {
    for (number, s) in Step::ALL.into_iter().enumerate() {
        ui.horizontal(|ui| {
            if s == Step::Export {
                ui.label("  ");
            } else {
                mark(ui, verdicts.of(s));
            }
            let open = s <= at || verdicts.open(s);
            let label = format!("{}. {}", number + 1, t.get(s.text_key()));
            if ui.add_enabled(open, egui::Button::selectable(s == at, label)).clicked() {
                editing.steps.write(GoTo(s));
            }
        });
    }
}

/// What the step the child is at shows: its verdict, its fixes and its tools.
fn step_body(
    ui: &mut egui::Ui,
    step: Step,
    current: &CurrentModel,
    verdicts: &Verdicts,
    analyses: &Analyses,
    editing: &mut Editing,
) {
    let t = &analyses.texts;
    let revision = current.revision();
    match step {
        Step::Import => {
            ui.label(t.get(match verdicts.of(Step::Import) {
                Some(true) => "import_done",
                _ => "import_none",
            }));
        }
        Step::Export => export_step(ui, current, verdicts, t, editing),
        analysed => {
            ui.horizontal_wrapped(|ui| {
                mark(ui, verdicts.of(analysed));
                let said = analyses.verdict(analysed, revision).or_else(|| analyses.first_look(analysed, revision));
                ui.label(said.unwrap_or_else(|| t.get("checking")));
            });
            fixes(ui, analysed, current, analyses, editing);
            if analysed == Step::Balance {
                test_balance(ui, t, revision, analyses, editing);
                foot(ui, t, editing);
            }
            if analysed == Step::Strength {
                look_inside(ui, revision, analyses, editing);
            }
            tools(ui, t, editing);
        }
    }
}

/// A rejected model exported anyway, with a warning: teachers printed unapproved models too.
fn for_the_teacher(ui: &mut egui::Ui, current: &CurrentModel, t: &Texts, editing: &mut Editing) {
    ui.collapsing(t.get("teacher"), |ui| {
        ui.colored_label(RED, t.get("teacher_warning"));
        if ui.button(t.get("export_anyway")).clicked() {
            editing.exports.write(ExportPrint);
        }
        export_result(ui, current, t, editing);
    });
}

/// The current step's suggested fixes as buttons, or a spinner while they are worked out; a
/// strut's button pointed at picks out the piece it joins.
fn fixes(ui: &mut egui::Ui, step: Step, current: &CurrentModel, analyses: &Analyses, editing: &mut Editing) {
    let t = &analyses.texts;
    let revision = current.revision();
    let concern = match step {
        Step::Connectedness => Concern::Connectedness,
        Step::Balance => Concern::Balance,
        _ => Concern::Strength,
    };
    let mut pointed = None;
    match analyses.suggestions.current(revision) {
        Some(offered) => {
            let pieces = analyses.connectedness.current(revision).map_or(&[][..], |c| &c.group_list);
            let on = OnModel { model: current.model(), bounds: current.bounds(), profile: &analyses.profile.0, pieces };
            let offered: Vec<_> = offered.iter().filter(|s| s.concern == concern).collect();
            if !offered.is_empty() {
                ui.strong(t.get("fix_it"));
            }
            // Many loose pieces make many buttons: they scroll, so the panel fits the window.
            egui::ScrollArea::vertical().max_height(FIXES_HEIGHT).show(ui, |ui| {
                for suggestion in offered {
                    let button = ui
                        .button(words::suggestion(t, suggestion, on))
                        .on_hover_text(words::suggestion_why(t, suggestion, on));
                    if let (true, Aim::JoinPiece { piece }) = (button.hovered(), suggestion.aim) {
                        pointed = Some(piece);
                    }
                    if button.clicked() {
                        editing.edits.write(Edit::Apply(suggestion.correction.clone()));
                    }
                }
            });
        }
        None if analyses.suggestions.busy() => {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(t.get("looking_for_fixes"));
            });
        }
        None => {}
    }
    editing.pointed.set_if_neq(PointedPiece(pointed));
}

/// The balance test: let the model go and watch it stand or fall; again, a nudge, and back.
fn test_balance(ui: &mut egui::Ui, t: &Texts, revision: u64, analyses: &Analyses, editing: &mut Editing) {
    let Some(balance) = analyses.balance.current(revision) else { return };
    ui.separator();
    let Some(fall) = &editing.fall else {
        // A large model's hull takes a moment to work out before it is let go.
        if editing.dropping.busy() {
            ui.label(t.get("sim_watch"));
        } else if ui.button(t.get("test_balance")).clicked() {
            editing.simulate.write(Simulate::Start(Start::Upright));
        }
        return;
    };
    let angle = |deg: f32| ("degrees", figure(deg.into(), 0));
    ui.label(match (fall.rest_seconds(), fall.fell(), fall.start) {
        (None, _, _) => t.get("sim_watch"),
        (Some(_), true, _) => t.fill("sim_fell", &[angle(fall.tilt_deg)]),
        (Some(_), false, Start::Nudged) => t.fill("sim_nudged", &[angle(fall.start_tilt_deg)]),
        (Some(_), false, Start::Upright) => t.get("sim_stands"),
    });
    ui.horizontal(|ui| {
        if ui.button(t.get("sim_again")).clicked() {
            editing.simulate.write(Simulate::Start(Start::Upright));
        }
        if balance.tip_angle_deg > 0.0 && ui.button(t.get("sim_nudge")).clicked() {
            editing.simulate.write(Simulate::Start(Start::Nudged));
        }
        if ui.button(t.get("sim_close")).clicked() {
            editing.simulate.write(Simulate::Close);
        }
    });
}

/// Sliders for a pedestal and for flattening the foot, the model shown with them as they move.
fn foot(ui: &mut egui::Ui, t: &Texts, editing: &mut Editing) {
    ui.separator();
    ui.strong(t.get("give_it_a_foot"));
    let mut height = editing.pedestal.0;
    ui.add(egui::Slider::new(&mut height, 0.0..=30.0).suffix(" mm").text(t.get("pedestal")));
    if height != editing.pedestal.0 {
        editing.pedestal.0 = height;
    }
    let mut percent = editing.flatten.0;
    ui.add(egui::Slider::new(&mut percent, 0.0..=50.0).suffix(" %").text(t.get("flatten_bottom")));
    if percent != editing.flatten.0 {
        editing.flatten.0 = percent;
    }
    if let Some(correction) = editing.draft.0.clone()
        && ui.button(t.get("do_it")).clicked()
    {
        editing.edits.write(Edit::Apply(correction));
        editing.pedestal.0 = 0.0;
        editing.flatten.0 = 0.0;
    }
}

/// The cross-section viewer: which way to cut, where, and what the cut shows.
fn look_inside(ui: &mut egui::Ui, revision: u64, analyses: &Analyses, editing: &mut Editing) {
    let t = &analyses.texts;
    ui.separator();
    let mut plane = *editing.plane;
    ui.checkbox(&mut plane.shown, t.get("look_inside"));
    if plane.shown {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut plane.axis, 1, t.get("cut_flat"));
            ui.selectable_value(&mut plane.axis, 0, t.get("cut_side"));
            ui.selectable_value(&mut plane.axis, 2, t.get("cut_front"));
        });
        ui.add(egui::Slider::new(&mut plane.along, 0.0..=1.0).show_value(false).text(t.get("cut_where")));
        if let Some((_, section)) = analyses.cut.section.as_ref().filter(|(r, _)| *r == revision) {
            let area = ("area_mm2", figure(section.area(), 0));
            ui.label(match analyses.cut.safety_factor {
                Some(f) if f >= 1.0 => t.fill("cut_holds", &[area, ("factor", figure(f, 1))]),
                Some(f) => t.fill("cut_weak", &[area, ("percent", figure(f * 100.0, 0))]),
                None => t.fill("cut_free", &[area]),
            });
        }
    }
    if plane != *editing.plane {
        *editing.plane = plane;
    }
}

fn tools(ui: &mut egui::Ui, t: &Texts, editing: &mut Editing) {
    ui.separator();
    ui.horizontal(|ui| {
        ui.label(t.get("tool"));
        let tool = &mut *editing.tool;
        ui.selectable_value(tool, Tool::Strut, t.get("tool_strut")).on_hover_text(t.get("hint_strut"));
        ui.selectable_value(tool, Tool::Thicken, t.get("tool_thicken")).on_hover_text(t.get("hint_thicken"));
        ui.selectable_value(tool, Tool::Delete, t.get("tool_delete")).on_hover_text(t.get("hint_delete"));
    });
    ui.horizontal(|ui| {
        let history = &editing.corrections.history;
        if ui.add_enabled(history.can_undo(), egui::Button::new(t.get("undo"))).clicked() {
            editing.edits.write(Edit::Undo);
        }
        if ui.add_enabled(history.can_redo(), egui::Button::new(t.get("redo"))).clicked() {
            editing.edits.write(Edit::Redo);
        }
    });
    if let Some(refused) = &editing.corrections.refused {
        ui.colored_label(RED, t.fill("refused", &[("why", problems::correction_error(t, refused).into())]));
    }
}

/// Ready to print only when all three checks approve this revision; while one is worked out
/// again (after an undo), the step waits for it and offers no Save.
fn export_step(ui: &mut egui::Ui, current: &CurrentModel, verdicts: &Verdicts, t: &Texts, editing: &mut Editing) {
    if verdicts.of(Step::Export) != Some(true) {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(t.get("checking"));
        });
        return;
    }
    ui.label(t.get("ready"));
    if ui.button(t.fill("save", &[("name", print_name(current.path()).into())])).clicked() {
        editing.exports.write(ExportPrint);
    }
    export_result(ui, current, t, editing);
}

/// What the last export of this revision did, or a spinner while it runs.
fn export_result(ui: &mut egui::Ui, current: &CurrentModel, t: &Texts, editing: &Editing) {
    if editing.export.busy() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(t.get("saving"));
        });
    }
    match editing.export.current(current.revision()) {
        Some(Ok(done)) => {
            let folder = done.files[0].parent().map_or_else(String::new, |p| p.display().to_string());
            ui.colored_label(
                GREEN,
                t.fill("saved", &[("name", file_name(&done.files[0]).into()), ("folder", folder.into())]),
            );
            for repaired in summary::repairs(t, &done.repairs) {
                ui.small(repaired);
            }
        }
        Some(Err(error)) => {
            ui.colored_label(RED, t.fill("not_saved", &[("why", problems::export_error(t, error).into())]));
        }
        None => {}
    }
}
