//! Every colour the app shows, in one place: the model's step colours (as the thesis had them:
//! the main piece green, the rest red), the marks drawn on it, the panels and the room.

use bevy::prelude::*;
use printready_core::analysis::connectedness::Connectedness;

/// sRGB, as the model mesh's per-triangle colours take them.
pub type Srgb = [f32; 3];

/// A triangle with no material of its own.
pub const NO_MATERIAL: Srgb = [0.75, 0.75, 0.78];
/// The main printed piece, and every other piece.
pub const MAIN_PIECE: Srgb = [0.2, 0.75, 0.3];
pub const OTHER_PIECE: Srgb = [0.85, 0.15, 0.1];
/// Strength: twice the load it must carry or more, just enough, and where it breaks.
pub const STRONG: Srgb = MAIN_PIECE;
pub const JUST_STRONG_ENOUGH: Srgb = [0.95, 0.8, 0.2];
pub const BREAKS: Srgb = OTHER_PIECE;

/// A loose piece's ring and number, and the one whose fix is pointed at.
pub const LOOSE_PIECE: Color = Color::srgb(1.0, 0.3, 0.25);
pub const POINTED_PIECE: Color = Color::srgb(1.0, 1.0, 0.4);
/// A weak joint between pieces.
pub const WEAK_JOINT: Color = Color::srgb(1.0, 0.9, 0.1);
/// The floor hull, and a cut that holds.
pub const OUTLINE: Color = Color::WHITE;
/// The centre of mass and its line to the plate, and a cut that breaks.
pub const WARNING: Color = Color::srgb(0.9, 0.1, 0.1);
/// The edge the model tips over.
pub const TIP_EDGE: Color = Color::srgb(1.0, 0.55, 0.1);
/// A wall too thin to print.
pub const THIN_WALL: Color = Color::srgb(1.0, 0.55, 0.0);
/// A controller's tip and aiming ray, and the strut being drawn.
pub const TOOL: Color = Color::srgb(1.0, 0.85, 0.2);
pub const STRUT_PREVIEW: Color = Color::srgba(1.0, 0.85, 0.2, 0.7);
/// A controller's ray at the world panel.
pub const POINTER: Color = Color::srgb(0.55, 0.8, 1.0);
/// The simulator's hands: picked, not picked, and with a button held.
pub const HAND_PICKED: Color = Color::srgb(1.0, 0.85, 0.3);
pub const HAND: Color = Color::srgb(0.7, 0.7, 0.75);
pub const HAND_PRESSING: Color = Color::srgb(1.0, 0.45, 0.2);
pub const LEGEND_BACKGROUND: Color = Color::srgba(0.0, 0.0, 0.0, 0.6);

/// The room behind the model, the panel's picture in the headset, the plate and its grid.
pub const BACKGROUND: Color = Color::srgb(0.16, 0.17, 0.20);
pub const WORLD_PANEL_BACKGROUND: Color = Color::srgb(0.10, 0.11, 0.13);
pub const PLATE: Color = Color::srgb(0.32, 0.34, 0.38);
pub const GRID: Color = Color::srgba(0.8, 0.82, 0.86, 0.25);
/// The headset's room: a light wooden table on a darker floor, neither as bright as the model.
pub const TABLE: Color = Color::srgb(0.55, 0.45, 0.34);
pub const FLOOR: Color = Color::srgb(0.22, 0.23, 0.25);

/// The panel's marks for approved and rejected, in egui's bytes.
pub const APPROVED_RGB: [u8; 3] = [60, 190, 80];
pub const REJECTED_RGB: [u8; 3] = [220, 60, 50];

/// Each triangle's colour at the connectedness step: the main printed piece green, the rest red.
pub fn piece_colours(connectedness: &Connectedness) -> Vec<Srgb> {
    let one_piece = connectedness.groups <= 1;
    connectedness
        .triangle_group
        .iter()
        .map(|group| if one_piece || *group == Some(0) { MAIN_PIECE } else { OTHER_PIECE })
        .collect()
}

/// Each triangle's colour by the safety factor of the cuts through it: green from twice the load
/// it must carry, to yellow at just enough, to red where it would break; green where nothing hangs
/// on it.
pub fn strength_colours(safety_factors: &[Option<f64>]) -> Vec<Srgb> {
    let mix = |a: Srgb, b: Srgb, t: f64| {
        let t = t.clamp(0.0, 1.0) as f32;
        [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
    };
    safety_factors
        .iter()
        .map(|factor| match *factor {
            None => STRONG,
            Some(f) if f >= 1.0 => mix(JUST_STRONG_ENOUGH, STRONG, f - 1.0),
            Some(f) => mix(BREAKS, JUST_STRONG_ENOUGH, (f - 0.5) * 2.0),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strength_goes_from_red_through_yellow_to_green() {
        let colours = strength_colours(&[Some(0.5), Some(0.75), Some(1.0), Some(2.0), Some(9.0), None]);
        let halfway = [0, 1, 2].map(|i| (BREAKS[i] + JUST_STRONG_ENOUGH[i]) / 2.0);
        let wanted = [BREAKS, halfway, JUST_STRONG_ENOUGH, STRONG, STRONG, STRONG];
        for (colour, wanted) in colours.iter().zip(wanted) {
            assert!(colour.iter().zip(wanted).all(|(c, w)| (c - w).abs() < 1e-6), "{colours:?}");
        }
    }
}
