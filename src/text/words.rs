//! What the analyses found, in a child's words (the app's language): the panel says it, the class
//! report writes it and the terminal's summaries print it, from the same figures.

use super::lang::{Texts, Value, figure};
use bevy::math::DVec3;
use printready_core::analysis::balance::Balance;
use printready_core::analysis::connectedness::{Connectedness, Group, WeakJointKind};
use printready_core::analysis::strength::{Deciding, Strength};
use printready_core::edit::corrections::Correction;
use printready_core::edit::suggestions::{Aim, Suggestion};
use printready_core::{Model, PrintProfile};

/// Where the words are read: beside the model drawn in the analyses' colours (the app, the class
/// report), which the words point at; or as plain text (the terminal, the inspector), where they
/// say the places in millimetres instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Medium {
    Coloured,
    Plain,
}

fn one_decimal(x: f64) -> Value {
    figure(x, 1)
}

/// A point at print size, in millimetres.
fn point(t: &Texts, p: [f64; 3]) -> Value {
    t.fill("point", &[("x_mm", one_decimal(p[0])), ("y_mm", one_decimal(p[1])), ("z_mm", one_decimal(p[2]))]).into()
}

/// Does it print in one piece, and if not, why.
pub fn connectedness(t: &Texts, c: &Connectedness, medium: Medium) -> String {
    let joint = |kind: WeakJointKind| -> Value {
        t.get(match kind {
            WeakJointKind::Edge => "joint_edge",
            WeakJointKind::Point => "joint_point",
            WeakJointKind::Neck => "joint_neck",
        })
        .into()
    };
    if c.approved {
        t.get("one_piece")
    } else if c.groups == 0 {
        t.get("nothing_to_print")
    } else if c.groups > 1 {
        let pieces = ("pieces", c.groups.into());
        let mut text = match (medium, c.group_list.get(1)) {
            (Medium::Plain, Some(first_loose)) => t.fill(
                "pieces_apart",
                &[pieces, ("loose", (c.groups - 1).into()), ("place", point(t, first_loose.centroid_mm))],
            ),
            _ => t.fill("pieces", &[pieces]),
        };
        if c.floating_groups > 0 {
            text += " ";
            text += &t.fill("pieces_floating", &[("floating", c.floating_groups.into())]);
        }
        if let (Medium::Plain, Some(j)) = (medium, c.weak_joints.first()) {
            text += " ";
            text += &t.fill("pieces_meet", &[("joint", joint(j.kind)), ("place", point(t, j.position_mm))]);
        }
        text
    } else {
        match (medium, c.weak_joints.first()) {
            (Medium::Plain, Some(j)) => {
                t.fill("weak_joint_at", &[("joint", joint(j.kind)), ("place", point(t, j.position_mm))])
            }
            _ => t.get("weak_joint"),
        }
    }
}

/// Does it stand, and by how much; in plain text, over which edge it tips.
pub fn balance(t: &Texts, b: &Balance, medium: Medium) -> String {
    let degrees = ("degrees", one_decimal(b.tip_angle_deg));
    let mut text = if b.approved {
        t.fill("stands", &[degrees])
    } else if b.margin_mm <= 0.0 {
        t.fill("falls", &[("past_mm", one_decimal(-b.margin_mm))])
    } else {
        t.fill("wobbly", &[degrees])
    };
    if medium == Medium::Plain {
        let [from, to] = b.tip_edge_mm;
        text += " ";
        text += &t.fill("tips_over", &[("from", point(t, from)), ("to", point(t, to))]);
    }
    text
}

/// The tilt the profile wants a model to take before it falls.
pub fn tilt_wanted(t: &Texts, profile: &PrintProfile) -> String {
    t.fill("tilt_wanted", &[("degrees", one_decimal(profile.min_tip_angle_deg))])
}

/// Is it strong enough: its thin walls and the place that breaks or buckles first in a drop.
pub fn strength(t: &Texts, s: &Strength, medium: Medium) -> String {
    let mut problems = Vec::new();
    if let Some(thinnest) = s.thin_regions.iter().map(|r| r.thickness_mm).reduce(f64::min) {
        let said = [("places", s.thin_regions.len().into()), ("thinnest_mm", figure(thinnest, 2))];
        problems.push(match (medium, s.thin_regions.first()) {
            (Medium::Plain, Some(first)) => {
                t.fill("too_thin_near", &[said[0].clone(), said[1].clone(), ("place", point(t, first.position_mm))])
            }
            _ => t.fill("too_thin", &said),
        });
    }
    let deciding = s.deciding.as_ref();
    if let Some(d) = deciding.filter(|d| d.safety_factor() < 1.0) {
        // What it holds, rounded down: a print that holds 99.7 % of the force does not hold 100 %.
        let percent = ("percent", figure((d.safety_factor() * 100.0).floor(), 0));
        problems.push(match (medium, d) {
            (Medium::Plain, Deciding::Sections(weak)) => t.fill(
                "breaks_at",
                &[
                    ("axis", weak.axis.into()),
                    ("offset_mm", one_decimal(weak.offset_mm)),
                    ("place", point(t, weak.position_mm)),
                    percent,
                ],
            ),
            (Medium::Plain, Deciding::FiniteElements(place)) => {
                t.fill("breaks_near", &[("place", point(t, place.position_mm)), percent])
            }
            (Medium::Plain, Deciding::Buckling(b)) => {
                t.fill("buckles_near", &[("place", point(t, b.position_mm)), percent])
            }
            (_, Deciding::Buckling(_)) => t.fill("buckles", &[percent]),
            _ => t.fill("breaks", &[percent]),
        });
    }
    let verdict = match (problems.is_empty(), deciding) {
        (false, _) => problems.join(" "),
        (true, Some(d)) => t.fill("strong", &[("factor", one_decimal(d.safety_factor()))]),
        (true, None) => t.get("strong_nothing_hangs"),
    };
    match &s.held_both_ways {
        Some(held) if !held.judged_by_finite_elements => format!("{verdict} {}", t.get("held_unjudged")),
        Some(held) if !held.too_thin_for_the_elements.is_empty() => format!("{verdict} {}", t.get("held_too_thin")),
        _ => verdict,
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
    let mm = |name: &'static str, x: f64| (name, one_decimal(x * on.mm_per_unit()));
    match (&suggestion.correction, suggestion.aim) {
        (Correction::AddStrut { from, to, .. }, Aim::JoinPiece { piece: p }) => t.fill(
            "fix_strut",
            &[
                ("number", piece_number(p).into()),
                mm("length_mm", from.distance(*to)),
                ("piece", piece(t, on, p).into()),
            ],
        ),
        (Correction::AddStrut { radius, .. }, Aim::Stiffen { .. }) => {
            t.fill("fix_stiffen", &[mm("thickness_mm", 2.0 * radius)])
        }
        (Correction::AddStrut { radius, .. }, _) => t.fill("fix_reinforce", &[mm("thickness_mm", 2.0 * radius)]),
        (Correction::AddPedestal { height }, _) => t.fill("fix_pedestal", &[mm("height_mm", *height)]),
        (Correction::FlattenGround { fraction }, _) => t.fill("fix_flatten", &[percent(*fraction)]),
        (Correction::Thicken { amount, .. }, _) => t.fill("fix_thicken", &[mm("by_mm", 2.0 * amount)]),
        (Correction::DeleteComponent { .. }, _) => t.get("tool_delete"),
    }
}

/// Why a fix is suggested and what it does, at print size: the words shown when it is pointed at.
pub fn suggestion_why(t: &Texts, suggestion: &Suggestion, on: OnModel) -> String {
    let mm = |name: &'static str, x: f64| (name, one_decimal(x * on.mm_per_unit()));
    match (&suggestion.correction, suggestion.aim) {
        (Correction::AddStrut { .. }, Aim::JoinPiece { piece: p }) => {
            let floats = on.pieces.get(p).is_some_and(|g| g.floating);
            t.fill(if floats { "why_join_floating" } else { "why_join_apart" }, &[("number", piece_number(p).into())])
        }
        (Correction::AddStrut { from, to, radius }, Aim::Hold { holds }) => t.fill(
            if holds { "why_hold" } else { "why_hold_more" },
            &[mm("thickness_mm", 2.0 * radius), mm("length_mm", from.distance(*to))],
        ),
        (Correction::AddStrut { from, to, radius }, Aim::Stiffen { holds }) => t.fill(
            if holds { "why_stiffen" } else { "why_stiffen_more" },
            &[mm("thickness_mm", 2.0 * radius), mm("length_mm", from.distance(*to))],
        ),
        (Correction::AddPedestal { height }, _) => t.fill("why_pedestal", &[mm("height_mm", *height)]),
        (Correction::FlattenGround { fraction }, _) => t.fill("why_flatten", &[percent(*fraction)]),
        (Correction::Thicken { amount, .. }, Aim::Thicken { from_mm, prints }) => t.fill(
            if prints { "why_thicken" } else { "why_thicken_more" },
            &[("wall_mm", one_decimal(from_mm)), mm("by_mm", 2.0 * amount)],
        ),
        // An aim no such correction serves: said as what it does.
        _ => self::suggestion(t, suggestion, on),
    }
}

fn percent(fraction: f64) -> (&'static str, Value) {
    ("percent", figure(fraction * 100.0, 0))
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
    t.fill(key, &[("place", place(t, at, on.bounds.0, on.bounds.1).into()), ("size_mm", one_decimal(group.extent_mm))])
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
    t.fill("place", &[("height", t.get(height).into()), ("side", t.get(side).into())])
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
        strong.deciding = None;
        let said = |language| strength(&Texts::of(language), &strong, Medium::Coloured);
        assert_eq!(said(Language::Nl), "Het is stevig: geen deel hangt aan een ander.");
        assert_eq!(said(Language::En), "It is strong: no part of it hangs on another.");
    }

    #[test]
    fn a_deck_the_solve_draws_too_thick_is_said_to_be_unchecked() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/bridge.obj");
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
        let mut s = printready_core::analysis::strength::analyse(&model, &Solid::build(&model, &profile), &profile);
        let said = |s: &Strength| strength(&Texts::of(Language::En), s, Medium::Plain);
        let held = s.held_both_ways.as_ref().unwrap();
        assert!(held.judged_by_finite_elements && held.too_thin_for_the_elements.is_empty(), "{held:?}");
        let checked = said(&s);
        assert!(!checked.contains("held up from both sides"), "{checked}");
        let held = s.held_both_ways.as_mut().unwrap();
        held.too_thin_for_the_elements.push(held.narrowest[0].clone());
        assert_eq!(
            said(&s),
            format!(
                "{checked} Where it is held up from both sides, like a bridge's deck, it is in places too thin for the \
                 strength test to check."
            )
        );
    }

    #[test]
    fn a_table_on_a_slender_leg_is_said_to_buckle_where_it_gives_way() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/table.obj");
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
        let s = printready_core::analysis::strength::analyse(&model, &Solid::build(&model, &profile), &profile);
        let Some(Deciding::Buckling(b)) = &s.deciding else { panic!("decided by {:?}", s.deciding) };
        let percent = (b.load_factor * 100.0).floor();
        let said = |language, medium| strength(&Texts::of(language), &s, medium);
        let plain = said(Language::En, Medium::Plain);
        assert!(plain.starts_with("It is too slender near "), "{plain}");
        assert!(
            plain.ends_with(&format!(
                ": in a drop it would bend sideways and snap, it holds only {percent}% of the force. Make it thicker \
                 or shorter."
            )),
            "{plain}"
        );
        assert_eq!(
            said(Language::Nl, Medium::Coloured),
            format!(
                "Het is te dun en te lang: bij een val buigt het opzij en knakt het, het houdt maar {percent}% van de kracht."
            )
        );
        // Just short of the force, it holds 99 %, not a rounded 100 %.
        let mut nearly = s.clone();
        if let Some(Deciding::Buckling(b)) = &mut nearly.deciding {
            b.load_factor = 0.997;
        }
        let said = strength(&Texts::of(Language::En), &nearly, Medium::Coloured);
        assert!(said.ends_with("it holds only 99% of the force."), "{said}");
    }

    #[test]
    fn a_strut_up_a_slender_leg_is_said_to_stiffen_it() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/table.obj");
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
        let on = OnModel { model: &model, bounds: model.bounds(), profile: &profile, pieces: &[] };
        let per_mm = 1.0 / model.print_scale(profile.target_size_mm);
        let strut = |holds| Suggestion {
            reason: String::new(),
            correction: Correction::AddStrut {
                from: DVec3::new(20.0, 1.5, 20.0) * per_mm,
                to: DVec3::new(20.0, 62.5, 20.0) * per_mm,
                radius: 1.5 * per_mm,
            },
            concern: printready_core::edit::suggestions::Concern::Strength,
            aim: Aim::Stiffen { holds },
        };
        let (en, nl) = (Texts::of(Language::En), Texts::of(Language::Nl));
        assert_eq!(suggestion(&en, &strut(true), on), "Add a strut 3.0 mm thick up the slender part");
        assert_eq!(
            suggestion_why(&en, &strut(true), on),
            "It is too slender and would bend sideways and snap in a drop: a strut 3.0 mm thick and 61.0 mm long up \
             it makes it hold."
        );
        assert!(suggestion_why(&nl, &strut(false), on).ends_with("maakt het stijver, maar nog niet stijf genoeg."));
    }

    #[test]
    fn a_bridge_is_said_to_be_unchecked_where_it_is_held_from_both_sides_until_the_solve_judges_it() {
        use printready_core::analysis::strength as analysis;
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/bridge.obj");
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
        let solid = Solid::build(&model, &profile);
        let unchecked = "Where it is held up from both sides, like a bridge's deck, it is not checked yet: that needs \
                         the full strength test.";
        let first_look =
            strength(&Texts::of(Language::En), &analysis::first_look(&model, &solid, &profile), Medium::Plain);
        assert!(first_look.ends_with(unchecked), "{first_look}");
        let solved = strength(&Texts::of(Language::En), &analysis::analyse(&model, &solid, &profile), Medium::Plain);
        assert!(!solved.contains(unchecked), "{solved}");
    }
}
