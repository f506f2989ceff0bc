//! What the panels share: the verdict marks and how long ago something happened.

use crate::palette;
use crate::text::lang::Texts;
use bevy_egui::egui;

pub const GREEN: egui::Color32 =
    egui::Color32::from_rgb(palette::APPROVED_RGB[0], palette::APPROVED_RGB[1], palette::APPROVED_RGB[2]);
pub const RED: egui::Color32 =
    egui::Color32::from_rgb(palette::REJECTED_RGB[0], palette::REJECTED_RGB[1], palette::REJECTED_RGB[2]);

/// A mark for a verdict: approved, rejected, or a spinner while it is worked out.
pub fn mark(ui: &mut egui::Ui, verdict: Option<bool>) {
    match verdict {
        Some(true) => ui.colored_label(GREEN, "✔"),
        Some(false) => ui.colored_label(RED, "✖"),
        None => ui.spinner(),
    };
}

/// "just now", "5 minutes ago", "3 hours ago" or "2 days ago".
pub fn how_long_ago(texts: &Texts, minutes: u64) -> String {
    match minutes {
        0 => texts.get("just_now"),
        m if m < 120 => texts.fill("minutes_ago", &[("minutes", m.into())]),
        m if m < 48 * 60 => texts.fill("hours_ago", &[("hours", (m / 60).into())]),
        m => texts.fill("days_ago", &[("days", (m / (24 * 60)).into())]),
    }
}

/// A path's file name, for a label.
pub fn file_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}
