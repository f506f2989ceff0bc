//! What the analyses found, in a child's words (the app's language): the panel says it, and the
//! class report writes it, from the same figures.

use super::lang::Texts;
use printready_core::analysis::balance::Balance;
use printready_core::analysis::connectedness::Connectedness;
use printready_core::analysis::strength::Strength;
use printready_core::edit::corrections::Correction;
use printready_core::edit::suggestions::{Concern, Suggestion};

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

/// A suggested fix: what it does and how big, at print size.
pub fn suggestion(t: &Texts, suggestion: &Suggestion, mm_per_unit: f64) -> String {
    let mm = |x: f64| ("mm", one_decimal(x * mm_per_unit));
    match (&suggestion.correction, suggestion.concern) {
        (Correction::AddStrut { from, to, .. }, Concern::Connectedness) => {
            t.fill("fix_strut", &[mm(from.distance(*to))])
        }
        (Correction::AddStrut { radius, .. }, _) => t.fill("fix_reinforce", &[mm(2.0 * radius)]),
        (Correction::AddPedestal { height }, _) => t.fill("fix_pedestal", &[mm(*height)]),
        (Correction::FlattenGround { fraction }, _) => {
            t.fill("fix_flatten", &[("percent", format!("{:.0}", fraction * 100.0))])
        }
        (Correction::Thicken { amount, .. }, _) => t.fill("fix_thicken", &[mm(2.0 * amount)]),
        // Never suggested: deleting is the child's choice.
        (Correction::DeleteComponent { .. }, _) => suggestion.reason.clone(),
    }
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
