//! Suggested fixes from the analyses, each a ready correction: the shortest strut that joins
//! each separate piece to the main one, and the lowest pedestal that makes the model stand.

use crate::balance::{self, Balance};
use crate::connectedness::Connectedness;
use crate::corrections::{Correction, History};
use crate::model::Model;
use crate::profile::PrintProfile;
use crate::solid::Solid;
use glam::DVec3;
use rstar::RTree;
use rstar::primitives::GeomWithData;

/// A correction with the reason it is offered, in a child's words.
#[derive(Clone, Debug, PartialEq)]
pub struct Suggestion {
    pub reason: String,
    pub correction: Correction,
}

/// Suggestions for what the analyses reject: struts first (a piece apart cannot be balanced),
/// then a pedestal.
pub fn suggest(
    model: &Model,
    connectedness: &Connectedness,
    balance: &Balance,
    profile: &PrintProfile,
) -> Vec<Suggestion> {
    let mut out = struts(model, connectedness, profile);
    if !balance.approved
        && let Some(s) = pedestal(model, profile)
    {
        out.push(s);
    }
    out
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
    // Two nozzle widths is the thinnest that prints; a strut a child can hold is thicker.
    let radius_mm = (2.0 * profile.nozzle_mm).max(1.5);
    let main: Vec<GeomWithData<[f64; 3], ()>> =
        group_points(model, connectedness, 0).into_iter().map(|p| GeomWithData::new(p.to_array(), ())).collect();
    let tree = RTree::bulk_load(main);
    (1..connectedness.groups as u32)
        .filter_map(|g| {
            let (from, to) = group_points(model, connectedness, g)
                .into_iter()
                .filter_map(|p| tree.nearest_neighbor(p.to_array()).map(|q| (p, DVec3::from_array(*q.geom()))))
                .min_by(|a, b| a.0.distance(a.1).total_cmp(&b.0.distance(b.1)))?;
            let length_mm = from.distance(to) * scale;
            let why = if connectedness.group_list[g as usize].floating { "floats" } else { "stands apart" };
            Some(Suggestion {
                reason: format!("a piece {why}: a {length_mm:.1} mm strut joins it to the main one"),
                correction: Correction::AddStrut { from, to, radius: radius_mm / scale },
            })
        })
        .collect()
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
/// more is suggested (at most `max_steps` corrections). Strength has no suggestions yet, so a
/// model too weak to print stays rejected.
pub fn auto_fix(model: &Model, profile: &PrintProfile, max_steps: usize) -> AutoFix {
    let mut fixed = AutoFix { model: model.clone(), history: History::default(), done: Vec::new(), approved: false };
    for _ in 0..=max_steps {
        let solid = Solid::build(&fixed.model, profile);
        let connectedness = crate::connectedness::analyse(&fixed.model, &solid, profile);
        let balance = balance::analyse(&fixed.model, &solid, profile);
        fixed.approved = connectedness.approved
            && balance.approved
            && crate::strength::analyse(&fixed.model, &solid, profile).approved;
        if fixed.approved || fixed.done.len() == max_steps {
            break;
        }
        let Some(first) = suggest(&fixed.model, &connectedness, &balance, profile).into_iter().next() else { break };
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
    use crate::axes::UpAxis;
    use crate::model::RawMesh;
    use crate::model::tests::raw_cube;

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
    fn a_floating_cube_gets_a_strut() {
        let model = boxes(&[(DVec3::ZERO, DVec3::splat(20.0)), (DVec3::new(0.0, 25.0, 0.0), DVec3::splat(20.0))]);
        let profile = PrintProfile { target_size_mm: 45.0, ..PrintProfile::default() };
        let fixed = auto_fix(&model, &profile, 4);
        assert!(fixed.done.first().is_some_and(|r| r.contains("strut")), "{:?}", fixed.done);
        let solid = Solid::build(&fixed.model, &profile);
        assert!(crate::connectedness::analyse(&fixed.model, &solid, &profile).approved);
        // The shortest strut joins the cubes' nearest corners, where it must bend to hold the
        // upper cube: strength rejects it in a drop.
        let strength = crate::strength::analyse(&fixed.model, &solid, &profile);
        assert!(!fixed.approved && !strength.approved, "{:?}", strength.weakest_sections);
    }
}
