//! Connectedness on synthetic models in the Blocks OBJ layout (one `o` per primitive, corners never
//! shared across primitives, a `vn` per face, a `vt` per corner), one model unit a millimetre.

use printready_core::analysis::connectedness::{self, Connectedness, WeakJointKind};
use printready_core::volume::solid::Solid;
mod common;

use common::{cuboid, load};
use std::f64::consts::PI;

/// A Blocks brush stroke: rings along a path joined by quads, each ring also closed by the hidden
/// polygon Blocks keeps, so every ring edge carries three triangles.
fn brush_tube(path: &[[f64; 3]], radius: f64) -> Vec<Vec<[f64; 3]>> {
    let sides = 12;
    let rings: Vec<Vec<[f64; 3]>> = path
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let next = path[(i + 1).min(path.len() - 1)];
            let prev = path[i.saturating_sub(1)];
            let d = [next[0] - prev[0], next[1] - prev[1]];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let side = [-d[1] / len, d[0] / len]; // in the xy plane, across the path
            (0..sides)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / sides as f64;
                    let (u, w) = (a.cos() * radius, a.sin() * radius);
                    [p[0] + side[0] * u, p[1] + side[1] * u, p[2] + w]
                })
                .collect()
        })
        .collect();
    let mut faces = Vec::new();
    for r in 0..rings.len() - 1 {
        for k in 0..sides {
            let (a, b) = (k, (k + 1) % sides);
            faces.push(vec![rings[r][a], rings[r + 1][a], rings[r + 1][b], rings[r][b]]);
        }
    }
    faces.push(rings[0].clone());
    for ring in &rings[1..] {
        faces.push(ring.clone()); // the hidden polygon at every ring, the last one the end cap
    }
    let last = faces.len() - 1;
    faces[last].reverse();
    faces
}

fn analyse(primitives: &[Vec<Vec<[f64; 3]>>]) -> Connectedness {
    let (model, profile) = load(primitives);
    let solid = Solid::build(&model, &profile);
    let result = connectedness::analyse(&model, &solid, &profile);
    let again = connectedness::analyse(&model, &Solid::build(&model, &profile), &profile);
    assert_eq!(result, again, "the same model gives the same report");
    result
}

fn counts(c: &Connectedness) -> (usize, usize) {
    (c.groups_modelled, c.groups)
}

#[test]
fn two_overlapping_cubes() {
    let c = analyse(&[cuboid([0.; 3], [20.; 3]), cuboid([10., 5., 5.], [20.; 3])]);
    assert_eq!((c.components, counts(&c)), (2, (1, 1)));
    assert_eq!(c.contacts[0].kind, printready_core::spatial::contact::ContactKind::Overlap);
    assert!(c.approved, "{c:?}");
}

#[test]
fn cubes_stacked_face_to_face() {
    // Coincident corners weld: one component, its touching faces inside the solid.
    let c = analyse(&[cuboid([0.; 3], [20.; 3]), cuboid([0., 20., 0.], [20.; 3])]);
    assert_eq!((c.components, counts(&c)), (1, (1, 1)));
    assert!(c.approved);
    let offset = analyse(&[cuboid([0.; 3], [20.; 3]), cuboid([7., 20., 3.], [20.; 3])]);
    assert_eq!(counts(&offset), (1, 1));
    assert_eq!(offset.contacts[0].kind, printready_core::spatial::contact::ContactKind::Face);
    assert!(offset.approved);
}

#[test]
fn a_cube_inside_a_cube() {
    let c = analyse(&[cuboid([0.; 3], [30.; 3]), cuboid([10.; 3], [5.; 3])]);
    assert_eq!(counts(&c), (1, 1));
    assert_eq!(c.contacts[0].kind, printready_core::spatial::contact::ContactKind::Inside);
    assert_eq!((c.contacts[0].a, c.contacts[0].b), (1, 0));
    assert!(c.approved);
}

#[test]
fn a_cube_floating_above_another() {
    let c = analyse(&[cuboid([0.; 3], [20.; 3]), cuboid([0., 25., 0.], [20.; 3])]);
    assert_eq!(counts(&c), (2, 2));
    assert_eq!(c.floating_groups, 1);
    assert!(c.group_list[1].floating && !c.group_list[0].floating, "{:?}", c.group_list);
    assert!(!c.approved);
}

#[test]
fn towers_sharing_one_edge() {
    let c = analyse(&[cuboid([0.; 3], [30., 60., 30.]), cuboid([30., 0., 30.], [30., 60., 30.])]);
    assert_eq!(counts(&c), (1, 2));
    assert_eq!(c.weak_joints.len(), 1);
    let joint = &c.weak_joints[0];
    assert_eq!(joint.kind, WeakJointKind::Edge);
    // On the shared edge x = 30, z = 30, halfway up.
    let [x, y, z] = joint.position_mm;
    assert!((x - 30.0).abs() < 0.5 && (z - 30.0).abs() < 0.5 && (y - 30.0).abs() < 1.0, "{:?}", joint.position_mm);
    assert!(!c.approved);
}

#[test]
fn towers_sharing_one_corner() {
    let c = analyse(&[cuboid([0.; 3], [30.; 3]), cuboid([30., 30., 30.], [30.; 3])]);
    assert_eq!(counts(&c), (1, 2));
    assert_eq!(c.weak_joints.len(), 1);
    assert_eq!(c.weak_joints[0].kind, WeakJointKind::Point);
    assert_eq!(c.floating_groups, 1, "the upper cube starts 30 mm above the plate");
}

#[test]
fn a_brush_tube_arch_is_one_solid() {
    let path: Vec<[f64; 3]> = (0..=16)
        .map(|i| {
            let a = PI * i as f64 / 16.0;
            [40.0 * a.cos(), 40.0 * a.sin() + 4.0, 0.0]
        })
        .collect();
    let c = analyse(&[brush_tube(&path, 4.0)]);
    assert_eq!((c.components, counts(&c)), (1, (1, 1)));
    assert!(c.weak_joints.is_empty(), "{:?}", c.weak_joints);
    assert!(c.approved, "{c:?}");
}

#[test]
fn a_post_thinner_than_two_nozzles_is_a_neck() {
    let c = analyse(&[
        cuboid([0.; 3], [60., 5., 60.]),
        cuboid([29.8, 5., 29.8], [0.4, 60., 0.4]),
        cuboid([10., 65., 10.], [40., 5., 40.]),
    ]);
    assert!(!c.approved);
    let necks: Vec<_> = c.weak_joints.iter().filter(|j| j.kind == WeakJointKind::Neck).collect();
    assert!(!necks.is_empty(), "{:?}", c.weak_joints);
    for neck in necks {
        let [x, y, z] = neck.position_mm;
        assert!(
            (x - 30.0).abs() < 1.0 && (z - 30.0).abs() < 1.0 && (5.0..=65.0).contains(&y),
            "{:?}",
            neck.position_mm
        );
    }
    let thick = analyse(&[cuboid([0.; 3], [60., 5., 60.]), cuboid([26., 5., 26.], [8., 60., 8.])]);
    assert!(thick.weak_joints.is_empty(), "{:?}", thick.weak_joints);
}

#[test]
fn a_model_too_thin_to_print_says_so() {
    let c = analyse(&[cuboid([0.; 3], [60., 0.2, 60.])]);
    assert_eq!(c.groups, 0);
    assert!(!c.approved);
}

#[test]
fn two_separate_towers_on_the_floor() {
    let c = analyse(&[cuboid([0.; 3], [20., 50., 20.]), cuboid([40., 0., 0.], [20., 50., 20.])]);
    assert_eq!(counts(&c), (2, 2));
    assert_eq!(c.floating_groups, 0);
    assert!(c.contacts.is_empty());
    assert!(!c.approved);
}
