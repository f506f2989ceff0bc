//! What the analyses found, in a child's words (the app's language): the panel says it, and the
//! class report writes it, from the same figures.

use super::lang::Texts;
use bevy::math::DVec3;
use printready_core::analysis::balance::Balance;
use printready_core::analysis::connectedness::{Connectedness, Group};
use printready_core::analysis::strength::Strength;
use printready_core::edit::corrections::Correction;
use printready_core::edit::suggestions::{Aim, Suggestion};
use printready_core::{Model, PrintProfile};

fn one_decimal(x: f64) -> String {
    format!("{x:.1}")
}

/// Does it print in one piece, and if not, why.
pub fn connectedness(t: &Texts, c: &Connectedness) -> String {
    if c.approved {
        t.get("one_piece").to_owned()
    } else if c.groups == 0 {
        t.get("nothing_to_print").to_owned()
    } else if c.groups > 1 {
        let mut text = t.fill("pieces", &[("n", c.groups.to_string())]);
        if c.floating_groups > 0 {
            text += &format!(" {}", t.fill("pieces_floating", &[("n", c.floating_groups.to_string())]));
        }
        text
    } else {
        t.get("weak_joint").to_owned()
    }
}

/// Does it stand, and by how much.
pub fn balance(t: &Texts, b: &Balance) -> String {
    if b.approved {
        t.fill("stands", &[("angle", one_decimal(b.tip_angle_deg))])
    } else if b.margin_mm <= 0.0 {
        t.fill("falls", &[("mm", one_decimal(-b.margin_mm))])
    } else {
        t.fill("wobbly", &[("angle", one_decimal(b.tip_angle_deg))])
    }
}

/// Is it strong enough: its thin walls and the cut that breaks first in a drop.
pub fn strength(t: &Texts, s: &Strength) -> String {
    let mut problems = Vec::new();
    if let Some(thinnest) = s.thin_regions.iter().map(|r| r.thickness_mm).reduce(f64::min) {
        let (n, mm) = (s.thin_regions.len(), ("mm", format!("{thinnest:.2}")));
        problems.push(if n == 1 {
            t.fill("too_thin_one", &[mm])
        } else {
            t.fill("too_thin", &[("n", n.to_string()), mm])
        });
    }
    if let Some(f) = s.min_safety_factor.filter(|f| *f < 1.0) {
        problems.push(t.fill("breaks", &[("percent", format!("{:.0}", f * 100.0))]));
    }
    match (problems.is_empty(), s.min_safety_factor) {
        (false, _) => problems.join(" "),
        (true, Some(f)) => t.fill("strong", &[("factor", one_decimal(f))]),
        (true, None) => t.get("strong_nothing_hangs").to_owned(),
    }
}

/// What a suggestion's words are about: the model, its bounds (model units), the profile that
/// sizes the print, and the connectedness report's pieces.
#[derive(Clone, Copy)]
pub struct OnModel<'a> {
    pub model: &'a Model,
    pub bounds: (DVec3, DVec3),
    pub profile: &'a PrintProfile,
    pub pieces: &'a [Group],
}

impl OnModel<'_> {
    fn mm_per_unit(&self) -> f64 {
        self.model.print_scale(self.profile.target_size_mm)
    }
}

/// A suggested fix: what it does and how big, at print size; a strut that joins a loose piece
/// says which piece (by the number beside its marker), where it is and how big.
pub fn suggestion(t: &Texts, suggestion: &Suggestion, on: OnModel) -> String {
    let mm = |x: f64| ("mm", one_decimal(x * on.mm_per_unit()));
    match (&suggestion.correction, suggestion.aim) {
        (Correction::AddStrut { from, to, .. }, Aim::JoinPiece { piece: p }) => {
            t.fill("fix_strut", &[("number", piece_number(p)), mm(from.distance(*to)), ("piece", piece(t, on, p))])
        }
        (Correction::AddStrut { radius, .. }, _) => t.fill("fix_reinforce", &[mm(2.0 * radius)]),
        (Correction::AddPedestal { height }, _) => t.fill("fix_pedestal", &[mm(*height)]),
        (Correction::FlattenGround { fraction }, _) => t.fill("fix_flatten", &[percent(*fraction)]),
        (Correction::Thicken { amount, .. }, _) => t.fill("fix_thicken", &[mm(2.0 * amount)]),
        (Correction::DeleteComponent { .. }, _) => t.get("tool_delete").to_owned(),
    }
}

/// Why a fix is suggested and what it does, at print size: the words shown when it is pointed at.
pub fn suggestion_why(t: &Texts, suggestion: &Suggestion, on: OnModel) -> String {
    let mm = |name: &'static str, x: f64| (name, one_decimal(x * on.mm_per_unit()));
    match (&suggestion.correction, suggestion.aim) {
        (Correction::AddStrut { .. }, Aim::JoinPiece { piece: p }) => {
            let floats = on.pieces.get(p).is_some_and(|g| g.floating);
            t.fill(if floats { "why_join_floating" } else { "why_join_apart" }, &[("number", piece_number(p))])
        }
        (Correction::AddStrut { from, to, radius }, Aim::Hold { holds }) => t.fill(
            if holds { "why_hold" } else { "why_hold_more" },
            &[mm("mm", 2.0 * radius), mm("length", from.distance(*to))],
        ),
        (Correction::AddPedestal { height }, _) => t.fill("why_pedestal", &[mm("mm", *height)]),
        (Correction::FlattenGround { fraction }, _) => t.fill("why_flatten", &[percent(*fraction)]),
        (Correction::Thicken { amount, .. }, Aim::Thicken { from_mm, prints }) => t.fill(
            if prints { "why_thicken" } else { "why_thicken_more" },
            &[("mm", one_decimal(from_mm)), mm("by", 2.0 * amount)],
        ),
        // An aim no such correction serves: said as what it does.
        _ => self::suggestion(t, suggestion, on),
    }
}

fn percent(fraction: f64) -> (&'static str, String) {
    ("percent", format!("{:.0}", fraction * 100.0))
}

/// The number a piece is shown with: the main piece is 1, the loose ones 2, 3 and so on.
pub fn piece_number(piece: usize) -> String {
    (piece + 1).to_string()
}

/// A piece in words a child can follow: whether it floats or stands apart, where it is on the
/// model as the app first shows it (seen from the front) and how big it is.
pub fn piece(t: &Texts, on: OnModel, piece: usize) -> String {
    let Some(group) = on.pieces.get(piece) else { return piece_number(piece) };
    let at = on.model.up.to_internal(DVec3::from_array(group.centroid_mm)) / on.mm_per_unit();
    let key = if group.floating { "piece_floating" } else { "piece_standing" };
    t.fill(key, &[("place", place(t, at, on.bounds.0, on.bounds.1)), ("size", one_decimal(group.extent_mm))])
}

/// Where `at` is in the box from `lo` to `hi` (the internal frame, Y up, the front towards +Z,
/// where the camera first looks from): high up, halfway or low down, and on which side.
fn place(t: &Texts, at: DVec3, lo: DVec3, hi: DVec3) -> String {
    let share = (at - lo) / (hi - lo).max(DVec3::splat(1e-9)) - 0.5;
    let height = match share.y {
        y if y > 1.0 / 6.0 => "place_high",
        y if y < -1.0 / 6.0 => "place_low",
        _ => "place_halfway",
    };
    let side = match (share.x, share.z) {
        (x, z) if x.abs().max(z.abs()) <= 1.0 / 6.0 => "side_middle",
        (x, z) if x.abs() >= z.abs() => {
            if x < 0.0 {
                "side_left"
            } else {
                "side_right"
            }
        }
        (_, z) => {
            if z > 0.0 {
                "side_front"
            } else {
                "side_back"
            }
        }
    };
    t.fill("place", &[("height", t.get(height).to_owned()), ("side", t.get(side).to_owned())])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::text::lang::Language;
    use printready_core::PrintProfile;
    use printready_core::io::import::{ImportOptions, load_path};
    use printready_core::volume::solid::Solid;

    #[test]
    fn a_model_with_nothing_hanging_is_strong_in_the_words_of_each_language() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/seesaw.obj");
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile::default();
        let mut strong =
            printready_core::analysis::strength::analyse(&model, &Solid::build(&model, &profile), &profile);
        strong.thin_regions.clear();
        strong.min_safety_factor = None;
        assert_eq!(strength(&Texts::of(Language::Nl), &strong), "Het is stevig: geen deel hangt aan een ander.");
        assert_eq!(strength(&Texts::of(Language::En), &strong), "It is strong: no part of it hangs on another.");
    }
}
