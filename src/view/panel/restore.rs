//! After a crash or a killed session: the corrections kept, and whether to go on from them; or,
//! when the model changed in Blocks since, that it opened as it is now and where they were kept.

use super::widgets::how_long_ago;
use crate::editing::autosave::{Restore, RestoreOffer, SetAside};
use crate::text::lang::Texts;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

/// A window at the top in the middle, for what the child is told on opening a model.
fn notice(title: String) -> egui::Window<'static> {
    egui::Window::new(title).anchor(egui::Align2::CENTER_TOP, [0.0, 40.0]).collapsible(false).resizable(false)
}

pub(super) fn show_restore_offer(
    mut contexts: EguiContexts,
    offer: Option<Res<RestoreOffer>>,
    texts: Res<Texts>,
    mut answers: MessageWriter<Restore>,
) -> Result {
    let Some(offer) = offer else { return Ok(()) };
    let ctx = contexts.ctx_mut()?;
    notice(texts.get("restore_title")).show(ctx, |ui| {
        let n = offer.saved.history.corrections().count();
        ui.label(texts.fill(
            "restore_text",
            &[("corrections", n.into()), ("when", how_long_ago(&texts, offer.minutes_ago()).into())],
        ));
        ui.horizontal(|ui| {
            if ui.button(texts.get("restore_accept")).clicked() {
                answers.write(Restore::Accept);
            }
            if ui.button(texts.get("restore_decline")).clicked() {
                answers.write(Restore::Decline);
            }
        });
    });
    Ok(())
}

pub(super) fn show_set_aside(
    mut contexts: EguiContexts,
    mut commands: Commands,
    set_aside: Option<Res<SetAside>>,
    texts: Res<Texts>,
) -> Result {
    let Some(set_aside) = set_aside else { return Ok(()) };
    let ctx = contexts.ctx_mut()?;
    notice(texts.get("set_aside_title")).show(ctx, |ui| {
        ui.label(texts.fill("set_aside_text", &[("file", set_aside.file.display().to_string().into())]));
        if ui.button(texts.get("set_aside_ok")).clicked() {
            commands.remove_resource::<SetAside>();
        }
    });
    Ok(())
}
