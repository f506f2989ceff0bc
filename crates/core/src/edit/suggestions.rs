//! Suggested fixes from the analyses, each a ready correction: the shortest strut that joins
//! each separate piece to the main one, the lowest pedestal that makes the model stand, a strut
//! through the weakest section that makes the model survive a drop, and a strut up a member too
//! slender to hold its load without buckling.

use crate::analysis::balance::{self, Balance};
use crate::analysis::connectedness::Connectedness;
use crate::analysis::strength::{self, Strength};
use crate::edit::corrections::{Correction, History};
use crate::mesh::model::Model;
use crate::profile::PrintProfile;
use crate::volume::sections::{Cut, Side, print_section};
use crate::volume::solid::Solid;
use crate::volume::thickness;
use glam::DVec3;
use rstar::RTree;
use rstar::primitives::GeomWithData;

/// The radius of a strut a child can hold without snapping it, millimetres at print scale.
const STRUT_RADIUS_MM: f64 = 1.5;

/// The radius of a strut that joins pieces: one a child can hold, and never thinner than prints.
pub fn strut_radius_mm(profile: &PrintProfile) -> f64 {
    profile.min_feature_mm().max(STRUT_RADIUS_MM)
}

/// A correction with the reason it is offered.
#[derive(Clone, Debug, PartialEq)]
pub struct Suggestion {
    /// Why, in English, for the report and the command line.
    pub reason: String,
    pub correction: Correction,
    /// The analysis whose verdict it is made to improve.
    pub concern: Concern,
    /// What it is for, with the figures the app's words need.
    pub aim: Aim,
}

/// What a suggestion is for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Aim {
    /// Joins the loose piece `group_list[piece]` of the connectedness report to the main one.
    JoinPiece { piece: usize },
    /// Makes the model stand.
    Stand,
    /// Strengthens the section that would break in a drop: enough that it holds, or only more.
    Hold { holds: bool },
    /// Stiffens the member that would buckle in a drop: enough that it holds, or only more.
    Stiffen { holds: bool },
    /// Thickens the thinnest wall, `from_mm` thick: enough that every wall prints, or only more.
    Thicken { from_mm: f64, prints: bool },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Concern {
    Connectedness,
    Balance,
    Strength,
}

/// Suggestions for what the analyses reject: struts first (a piece apart cannot be balanced),
/// then a pedestal, then, for a model that is connected and stands, a strut through the place
/// that would break.
pub fn suggest(
    model: &Model,
    connectedness: &Connectedness,
    balance: &Balance,
    strength: &Strength,
    profile: &PrintProfile,
) -> Vec<Suggestion> {
    let mut out = struts(model, connectedness, profile);
    if !balance.approved {
        out.extend(pedestal(model, profile));
        out.extend(flatten(model, profile));
    }
    // One piece, perhaps held by a neck: the strut through the weakest place thickens the neck too.
    if out.is_empty() && connectedness.groups == 1 {
        out.extend(
            reinforcement(model, strength, profile)
                .or_else(|| stiffening(model, strength, profile))
                .or_else(|| thickening(model, strength, profile)),
        );
    }
    out
}

/// Thickening around the thinnest wall, by enough that it comes out a quarter above the minimum
/// feature, over a radius of 4 mm doubled up to the whole model: the smallest that leaves no wall
/// too thin, or failing that the one that leaves the fewest (then the thickest), if that is better
/// than before.
fn thickening(model: &Model, strength: &Strength, profile: &PrintProfile) -> Option<Suggestion> {
    let thinnest = strength.thin_regions.iter().min_by(|a, b| a.thickness_mm.total_cmp(&b.thickness_mm))?;
    let scale = model.print_scale(profile.target_size_mm);
    let centre = model.up.to_internal(DVec3::from_array(thinnest.position_mm)) / scale;
    // Both faces of the wall move out, so each goes half the way.
    let amount_mm = (1.25 * profile.min_feature_mm() - thinnest.thickness_mm) / 2.0;
    let verdict = |field: &thickness::ThicknessField| {
        let thin = field.thin_regions();
        (thin.len(), -thin.iter().map(|r| r.thickness_mm).fold(f64::INFINITY, f64::min))
    };
    let before = (strength.thin_regions.len(), -thinnest.thickness_mm);
    let (lo, hi) = model.bounds();
    let extent_mm = (hi - lo).max_element() * scale;
    let mut best: Option<((usize, f64), Suggestion)> = None;
    let mut radius_mm = 4.0;
    loop {
        let correction = Correction::Thicken { centre, radius: radius_mm / scale, amount: amount_mm / scale };
        let mut trial = model.clone();
        if History::default().apply(&mut trial, correction.clone()).is_ok() {
            let after = verdict(&thickness::measure(&trial, profile));
            if best.as_ref().is_none_or(|(b, _)| after < *b) {
                let reason = format!(
                    "a wall is {:.1} mm thin, too thin to print: thickening it by {:.1} mm makes it {}",
                    thinnest.thickness_mm,
                    2.0 * amount_mm,
                    if after.0 == 0 { "print" } else { "thicker" }
                );
                let aim = Aim::Thicken { from_mm: thinnest.thickness_mm, prints: after.0 == 0 };
                best = Some((after, Suggestion { reason, correction, concern: Concern::Strength, aim }));
            }
            if after.0 == 0 {
                break;
            }
        }
        if radius_mm >= extent_mm {
            break;
        }
        radius_mm *= 2.0;
    }
    best.filter(|(after, _)| *after < before).map(|(_, s)| s)
}

/// Points of each printed group: its triangles' corners and centres, model units.
fn group_points(model: &Model, connectedness: &Connectedness, group: u32) -> Vec<DVec3> {
    model
        .triangles
        .iter()
        .zip(&connectedness.triangle_group)
        .filter(|(_, g)| **g == Some(group))
        .flat_map(|(t, _)| {
            let [a, b, c] = t.vertices.map(|v| model.positions[v as usize]);
            [a, b, c, (a + b + c) / 3.0]
        })
        .collect()
}

fn struts(model: &Model, connectedness: &Connectedness, profile: &PrintProfile) -> Vec<Suggestion> {
    if connectedness.groups < 2 {
        return Vec::new();
    }
    let scale = model.print_scale(profile.target_size_mm);
    let radius_mm = strut_radius_mm(profile);
    let main: Vec<GeomWithData<[f64; 3], ()>> =
        group_points(model, connectedness, 0).into_iter().map(|p| GeomWithData::new(p.to_array(), ())).collect();
    let main_centre = main.iter().map(|p| DVec3::from_array(*p.geom())).sum::<DVec3>() / main.len().max(1) as f64;
    let tree = RTree::bulk_load(main);
    (1..connectedness.groups as u32)
        .filter_map(|g| {
            let points = group_points(model, connectedness, g);
            let (mut from, mut to) = points
                .iter()
                .filter_map(|&p| tree.nearest_neighbor(p.to_array()).map(|q| (p, DVec3::from_array(*q.geom()))))
                .min_by(|a, b| a.0.distance(a.1).total_cmp(&b.0.distance(b.1)))?;
            // Pieces that touch (along an edge, at a point) get a strut across the joint, from
            // one piece into the other, two radii each way.
            let radius = radius_mm / scale;
            if from.distance(to) < 2.0 * radius {
                let centre = points.iter().sum::<DVec3>() / points.len() as f64;
                let across = (main_centre - centre).normalize_or(DVec3::Y);
                let joint = (from + to) / 2.0;
                (from, to) = (joint - across * 2.0 * radius, joint + across * 2.0 * radius);
            }
            let length_mm = from.distance(to) * scale;
            let why = if connectedness.group_list[g as usize].floating { "floats" } else { "stands apart" };
            Some(Suggestion {
                reason: format!("a piece {why}: a {length_mm:.1} mm strut joins it to the main one"),
                correction: Correction::AddStrut { from, to, radius },
                concern: Concern::Connectedness,
                aim: Aim::JoinPiece { piece: g as usize },
            })
        })
        .collect()
}

/// A strut along the weakest cut's normal through its region, thick enough that a round section
/// would hold half again the load, and long enough that no section of the model is left too weak
/// ([`strut_through`]), if it leaves the model stronger than before.
fn reinforcement(model: &Model, strength: &Strength, profile: &PrintProfile) -> Option<Suggestion> {
    let weakest = strength.loads.first().filter(|l| l.safety_factor < 1.0)?;
    // A round section's stress falls with the cube of its radius.
    let equivalent_radius = (weakest.area_mm2 / std::f64::consts::PI).sqrt();
    let radius_mm = (equivalent_radius * (1.5 / weakest.safety_factor).cbrt()).max(STRUT_RADIUS_MM);
    let (factor, correction, length_mm) =
        strut_through(model, profile, weakest.cut.axis, weakest.centroid_mm, radius_mm, |trial| {
            // The sections judge the trials: the solve's verdict waits for the fix to be made.
            let result = strength::first_look(trial, &Solid::build(trial, profile), profile);
            Some(result.min_safety_factor.unwrap_or(f64::INFINITY))
        })?;
    let reason = format!(
        "it would break in a drop where it is thinnest across: a {:.1} mm thick strut {length_mm:.0} mm long through it makes it {}",
        2.0 * radius_mm,
        if factor >= 1.0 { "hold" } else { "stronger" }
    );
    let aim = Aim::Hold { holds: factor >= 1.0 };
    (factor > weakest.safety_factor).then_some(Suggestion { reason, correction, concern: Concern::Strength, aim })
}

/// A strut up the member that would buckle in a drop, through the part of the upright section
/// nearest where the first buckling mode bends most: as thick as a round member that holds half
/// again its load (the buckling load grows with the fourth power of the radius), and long enough
/// that it no longer buckles, each trial judged by the solve and the buckling search
/// ([`strut_through`]), if it raises the buckling load.
fn stiffening(model: &Model, strength: &Strength, profile: &PrintProfile) -> Option<Suggestion> {
    let buckling =
        strength.finite_elements.as_ref()?.buckling.as_ref().filter(|b| b.converged && b.load_factor < 1.0)?;
    let scale = model.print_scale(profile.target_size_mm);
    let at = model.up.to_internal(DVec3::from_array(buckling.position_mm));
    let section = print_section(model, scale, Cut { axis: 1, offset: at.y, side: Side::Above });
    let member = section
        .regions
        .iter()
        .min_by(|a, b| section.point(a.centroid).distance(at).total_cmp(&section.point(b.centroid).distance(at)))?;
    let equivalent_radius = (member.area / std::f64::consts::PI).sqrt();
    let radius_mm = (equivalent_radius * (1.5 / buckling.load_factor).powf(0.25)).max(STRUT_RADIUS_MM);
    let (factor, correction, length_mm) =
        strut_through(model, profile, 1, section.point(member.centroid), radius_mm, |trial| {
            let result = strength::analyse(trial, &Solid::build(trial, profile), profile);
            // A trial the solve or the search cannot judge says nothing; one with nothing
            // compressed holds.
            match result.finite_elements.filter(|f| f.converged)?.buckling {
                None => Some(f64::INFINITY),
                Some(b) => b.converged.then_some(b.load_factor),
            }
        })?;
    let reason = format!(
        "it is too slender and would buckle in a drop: a {:.1} mm thick strut {length_mm:.0} mm long up it makes it {}",
        2.0 * radius_mm,
        if factor >= 1.0 { "hold" } else { "stiffer" }
    );
    let aim = Aim::Stiffen { holds: factor >= 1.0 };
    (factor > buckling.load_factor).then_some(Suggestion { reason, correction, concern: Concern::Strength, aim })
}

/// Struts `radius_mm` thick along `axis` through `centre_mm` (print scale, internal frame),
/// 4 mm each way, doubled up to the whole model, each added to a copy of the model and judged by
/// `factor` (none: no verdict): the shortest whose factor reaches 1, or failing that the one with
/// the highest; its factor, the correction and its length, mm.
fn strut_through(
    model: &Model,
    profile: &PrintProfile,
    axis: usize,
    centre_mm: DVec3,
    radius_mm: f64,
    factor: impl Fn(&Model) -> Option<f64>,
) -> Option<(f64, Correction, f64)> {
    let scale = model.print_scale(profile.target_size_mm);
    let mut normal = DVec3::ZERO;
    normal[axis] = 1.0;
    let (lo, hi) = model.bounds();
    let (lo, hi) = (lo[axis] * scale, hi[axis] * scale);
    let centre = centre_mm[axis];
    let extent = hi - lo;
    let mut best: Option<(f64, Correction, f64)> = None;
    let mut half = 4.0;
    loop {
        // The strut's ends sink a radius into what they meet: keep them inside the model, so it
        // never pokes out under the model's foot.
        let (from, to) = ((centre - half).max(lo + radius_mm), (centre + half).min(hi - radius_mm));
        let end = |at: f64| (centre_mm + normal * (at - centre)) / scale;
        let correction = Correction::AddStrut { from: end(from), to: end(to), radius: radius_mm / scale };
        let mut trial = model.clone();
        if History::default().apply(&mut trial, correction.clone()).is_ok()
            && let Some(f) = factor(&trial)
        {
            if best.as_ref().is_none_or(|(b, _, _)| f > *b) {
                best = Some((f, correction, to - from));
            }
            if f >= 1.0 {
                break;
            }
        }
        if half >= extent {
            break;
        }
        half *= 2.0;
    }
    best
}

/// The least flattening of the model's foot, in steps of 5% of its height up to half of it, that
/// makes the model stand: the alternative to a pedestal that keeps the model's height.
fn flatten(model: &Model, profile: &PrintProfile) -> Option<Suggestion> {
    (1..=10).map(|step| f64::from(step) / 20.0).find_map(|fraction| {
        let correction = Correction::FlattenGround { fraction };
        let mut trial = model.clone();
        let stands = History::default().apply(&mut trial, correction.clone()).is_ok()
            && balance::analyse(&trial, &Solid::build(&trial, profile), profile).approved;
        stands.then(|| Suggestion {
            reason: format!(
                "it would fall over: flattening the bottom {:.0}% of its height gives it a foot to stand on",
                fraction * 100.0
            ),
            correction,
            concern: Concern::Balance,
            aim: Aim::Stand,
        })
    })
}

/// The lowest pedestal, in whole millimetres at print scale and no higher than the model, that
/// makes the model stand: doubled until one does, then halved back (a higher pedestal lowers the
/// centre of mass, so it never stands less).
fn pedestal(model: &Model, profile: &PrintProfile) -> Option<Suggestion> {
    let scale = model.print_scale(profile.target_size_mm);
    let (lo, hi) = model.bounds();
    let limit = ((hi.y - lo.y) * scale).ceil().max(1.0) as u32;
    let stands = |h: u32| {
        let mut trial = model.clone();
        History::default().apply(&mut trial, Correction::AddPedestal { height: f64::from(h) / scale }).is_ok()
            && balance::analyse(&trial, &Solid::build(&trial, profile), profile).approved
    };
    let mut high = 1;
    while !stands(high) {
        if high >= limit {
            return None;
        }
        high = (high * 2).min(limit);
    }
    let mut low = high / 2; // does not stand (or is zero)
    while high - low > 1 {
        let mid = (low + high) / 2;
        if stands(mid) { high = mid } else { low = mid }
    }
    Some(Suggestion {
        reason: format!("it would fall over: a {high} mm pedestal under the whole model makes it stand"),
        correction: Correction::AddPedestal { height: f64::from(high) / scale },
        concern: Concern::Balance,
        aim: Aim::Stand,
    })
}

/// What `fix --auto` did: the corrected model, its history and each reason acted on.
pub struct AutoFix {
    pub model: Model,
    pub history: History,
    pub done: Vec<String>,
    pub approved: bool,
}

/// Applies the first suggestion, re-analyses, and again, until every analysis approves or nothing
/// more is suggested (at most `max_steps` corrections).
pub fn auto_fix(model: &Model, profile: &PrintProfile, max_steps: usize) -> AutoFix {
    let mut fixed = AutoFix { model: model.clone(), history: History::default(), done: Vec::new(), approved: false };
    for _ in 0..=max_steps {
        let solid = Solid::build(&fixed.model, profile);
        let connectedness = crate::analysis::connectedness::analyse(&fixed.model, &solid, profile);
        let balance = balance::analyse(&fixed.model, &solid, profile);
        let strength = strength::analyse(&fixed.model, &solid, profile);
        fixed.approved = connectedness.approved && balance.approved && strength.approved;
        if fixed.approved || fixed.done.len() == max_steps {
            break;
        }
        let Some(first) = suggest(&fixed.model, &connectedness, &balance, &strength, profile).into_iter().next() else {
            break;
        };
        if fixed.history.apply(&mut fixed.model, first.correction).is_err() {
            break;
        }
        fixed.done.push(first.reason);
    }
    fixed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::axes::UpAxis;
    use crate::mesh::model::RawMesh;
    use crate::mesh::model::tests::raw_cube;

    fn boxes(list: &[(DVec3, DVec3)]) -> Model {
        let mut raw = RawMesh::default();
        for &(at, size) in list {
            let mut cube = raw_cube(DVec3::ZERO, 1.0);
            cube.positions.iter_mut().for_each(|p| *p = at + *p * size);
            let base = raw.positions.len() as u32;
            raw.positions.extend(cube.positions);
            raw.triangles.extend(cube.triangles.iter().map(|t| t.map(|v| v + base)));
        }
        Model::from_raw(raw, UpAxis::Y).unwrap()
    }

    #[test]
    fn the_overhang_gets_a_pedestal_and_stands() {
        let model =
            boxes(&[(DVec3::ZERO, DVec3::splat(20.0)), (DVec3::new(0.0, 20.0, 0.0), DVec3::new(60.0, 20.0, 20.0))]);
        let profile = PrintProfile { target_size_mm: 60.0, ..PrintProfile::default() };
        let fixed = auto_fix(&model, &profile, 4);
        assert!(fixed.approved, "{:?}", fixed.done);
        assert_eq!(fixed.done.len(), 1);
        assert!(fixed.done[0].contains("pedestal"), "{:?}", fixed.done);
    }

    #[test]
    fn the_overhang_can_stand_on_a_flattened_foot_instead() {
        let model =
            boxes(&[(DVec3::ZERO, DVec3::splat(20.0)), (DVec3::new(0.0, 20.0, 0.0), DVec3::new(60.0, 20.0, 20.0))]);
        let profile = PrintProfile { target_size_mm: 60.0, ..PrintProfile::default() };
        let flat = flatten(&model, &profile).expect("a flattened foot that stands");
        let Correction::FlattenGround { fraction } = flat.correction else { panic!("{flat:?}") };
        // Up to the foot's top (half the height) the foot shrinks to nothing and the box stands on
        // its whole underside; less leaves it on the foot.
        assert_eq!(fraction, 0.5, "{}", flat.reason);
        let mut fixed = model.clone();
        History::default().apply(&mut fixed, flat.correction).unwrap();
        assert!(balance::analyse(&fixed, &Solid::build(&fixed, &profile), &profile).approved);
    }

    #[test]
    fn a_table_whose_leg_buckles_gets_a_strut_up_the_leg_that_holds() {
        // The playground's table: a 2 x 60 x 2 leg under a 40 x 4 x 40 top.
        let model = boxes(&[
            (DVec3::new(19.0, 0.0, 19.0), DVec3::new(2.0, 60.0, 2.0)),
            (DVec3::new(0.0, 60.0, 0.0), DVec3::new(40.0, 4.0, 40.0)),
        ]);
        let profile = PrintProfile { target_size_mm: 64.0, ..PrintProfile::default() };
        let buckling_load = |model: &Model| {
            let strength = strength::analyse(model, &Solid::build(model, &profile), &profile);
            (strength.finite_elements.as_ref().and_then(|f| f.buckling.as_ref()).map(|b| b.load_factor), strength)
        };
        let (before, strength) = buckling_load(&model);
        assert!(before.is_some_and(|f| f < 1.0), "the leg buckles: {before:?}");
        let fix = stiffening(&model, &strength, &profile).expect("a strut up the leg");
        assert_eq!(fix.aim, Aim::Stiffen { holds: true }, "{}", fix.reason);
        let Correction::AddStrut { from, to, radius } = fix.correction else { panic!("{fix:?}") };
        // The thinnest strut a child can hold (a round leg that holds half again the load is
        // thinner), upright, through the leg's middle.
        assert!((radius - STRUT_RADIUS_MM).abs() < 1e-9, "{fix:?}");
        assert!(
            (from.x - 20.0).abs() < 0.5 && (from.z - 20.0).abs() < 0.5 && (to - from).normalize().y > 0.999,
            "{fix:?}"
        );
        let mut fixed = model.clone();
        History::default().apply(&mut fixed, fix.correction).unwrap();
        let (after, _) = buckling_load(&fixed);
        assert!(after.is_none_or(|f| f >= 1.0), "{after:?}: {}", fix.reason);
    }

    #[test]
    fn a_floating_cube_gets_a_strut() {
        let model = boxes(&[(DVec3::ZERO, DVec3::splat(20.0)), (DVec3::new(0.0, 25.0, 0.0), DVec3::splat(20.0))]);
        let profile = PrintProfile { target_size_mm: 45.0, ..PrintProfile::default() };
        let fixed = auto_fix(&model, &profile, 4);
        assert!(fixed.done.first().is_some_and(|r| r.contains("strut")), "{:?}", fixed.done);
        // The shortest strut joins the cubes' nearest corners, where it must bend to hold the
        // upper cube and would break in a drop: a thicker strut through it follows.
        assert_eq!(fixed.done.len(), 2, "{:?}", fixed.done);
        assert!(fixed.done[1].contains("would break in a drop"), "{:?}", fixed.done);
        assert!(fixed.approved, "{:?}", fixed.done);
    }
}
