//! Random and degenerate meshes through the import and all three analyses: nothing panics, every
//! figure is finite or the model is refused with a clear error, and the same input gives the same
//! report twice.

use glam::DVec3;
use printready_core::PrintProfile;
use printready_core::analysis::connectedness::{WeakJoint, WeakJointKind};
use printready_core::io::import::{ImportOptions, Problem, load_bytes};
use printready_core::report::ModelReport;
use proptest::prelude::*;
use std::fmt::Write as _;

/// A mesh's corners and triangles.
type Mesh = (Vec<DVec3>, Vec<[u32; 3]>);

/// An OBJ file of these corners and triangles (1-based, as OBJ counts).
fn obj(positions: &[DVec3], triangles: &[[u32; 3]]) -> String {
    let mut text = String::new();
    for p in positions {
        let _ = writeln!(text, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in triangles {
        let _ = writeln!(text, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    text
}

/// The corners of an axis-aligned box as eight points, and its twelve triangles.
fn cuboid(at: DVec3, size: DVec3, first: u32) -> Mesh {
    let corners =
        (0..8).map(|i| at + size * DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
    let faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles =
        faces.iter().flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]]).map(|t| t.map(|v| v + first)).collect();
    (corners, triangles)
}

/// A mesh a child, an exporter or a file from the internet might give: boxes at any scale (from
/// 1e-12 to 1e9), some coincident, some shifted, with stray, duplicate and zero-area triangles.
fn hostile_mesh() -> impl Strategy<Value = Mesh> {
    let scale = prop_oneof![Just(1e-12), Just(1e-3), Just(1.0), Just(25.0), Just(1e9)];
    let boxes = prop::collection::vec(
        ((-3.0..3.0f64, 0.0..3.0f64, -3.0..3.0f64), (0.0..2.0f64, 0.0..2.0f64, 0.0..2.0f64)),
        0..4,
    );
    let strays = prop::collection::vec((0usize..64, 0usize..64, 0usize..64), 0..6);
    (scale, boxes, strays, any::<bool>(), any::<bool>()).prop_map(|(scale, boxes, strays, duplicate, coincident)| {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        let mut add = |at: DVec3, size: DVec3| {
            let (p, t) = cuboid(at * scale, size * scale, positions.len() as u32);
            positions.extend(p);
            triangles.extend(t);
        };
        for ((x, y, z), (w, h, d)) in &boxes {
            add(DVec3::new(*x, *y, *z), DVec3::new(*w, *h, *d));
        }
        if coincident && let Some(((x, y, z), (w, h, d))) = boxes.first() {
            add(DVec3::new(*x, *y, *z), DVec3::new(*w, *h, *d));
        }
        if positions.is_empty() {
            // A single triangle, nothing else.
            positions.extend([DVec3::ZERO, DVec3::X * scale, DVec3::Y * scale]);
            triangles.push([0, 1, 2]);
        }
        let n = positions.len();
        // Stray triangles between any corners: zero-area ones where two indices meet.
        triangles.extend(strays.iter().map(|&(a, b, c)| [a % n, b % n, c % n].map(|v| v as u32)));
        if duplicate {
            triangles.push(triangles[0]);
        }
        (positions, triangles)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn hostile_meshes_give_finite_figures_or_a_clear_error_and_the_same_report_twice((positions, triangles) in hostile_mesh()) {
        let text = obj(&positions, &triangles);
        let profile = PrintProfile::default();
        let loaded = load_bytes(text.as_bytes(), "hostile.obj", &ImportOptions::default());
        let report = ModelReport::new("hostile.obj", &loaded, &profile);
        match &loaded {
            Ok(_) => prop_assert_eq!(report.first_non_finite(), None, "{}", text),
            Err(e) => prop_assert!(!e.to_string().is_empty() && report.error.is_some()),
        }
        let again = ModelReport::new("hostile.obj", &load_bytes(text.as_bytes(), "hostile.obj", &ImportOptions::default()), &profile);
        prop_assert_eq!(report, again);
    }
}

/// What a hostile case must give: a model of this many triangles (its figures all finite), or
/// this refusal.
#[derive(Debug)]
enum Outcome {
    Model { triangles: usize },
    Refused(Problem),
}

#[test]
fn the_hostile_corner_cases_one_by_one() {
    let profile = PrintProfile::default();
    let (cube, cube_triangles) = cuboid(DVec3::ZERO, DVec3::splat(10.0), 0);
    let cases: Vec<(&str, Mesh, Outcome)> = vec![
        (
            "a single triangle",
            (vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]),
            Outcome::Model { triangles: 1 },
        ),
        // Only a triangle whose corners weld together is dropped: the collinear one stays.
        (
            "a collinear triangle and one with a corner twice",
            (vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0], vec![[0, 1, 2], [0, 0, 1]]),
            Outcome::Model { triangles: 1 },
        ),
        (
            "triangles whose corners all weld together",
            (vec![DVec3::ZERO, DVec3::X], vec![[0, 0, 1], [1, 1, 1]]),
            Outcome::Refused(Problem::AllZeroArea),
        ),
        (
            "a cube 1e-12 across",
            (cube.iter().map(|p| *p * 1e-13).collect(), cube_triangles.clone()),
            Outcome::Model { triangles: 12 },
        ),
        (
            "a cube 1e9 across",
            (cube.iter().map(|p| *p * 1e8).collect(), cube_triangles.clone()),
            Outcome::Model { triangles: 12 },
        ),
        (
            "a cube twice over",
            (cube.iter().chain(&cube).copied().collect(), {
                let mut t = cube_triangles.clone();
                t.extend(cube_triangles.iter().map(|t| t.map(|v| v + 8)));
                t
            }),
            Outcome::Model { triangles: 12 },
        ),
        (
            "every triangle twice",
            (cube.clone(), cube_triangles.iter().chain(&cube_triangles).copied().collect()),
            Outcome::Model { triangles: 12 },
        ),
    ];
    for (name, (positions, triangles), outcome) in cases {
        let text = obj(&positions, &triangles);
        let loaded = load_bytes(text.as_bytes(), "case.obj", &ImportOptions::default());
        let report = ModelReport::new(name, &loaded, &profile);
        match (loaded, outcome) {
            (Ok(loaded), Outcome::Model { triangles }) => {
                assert_eq!(loaded.model.triangles.len(), triangles, "{name}");
                assert_eq!(report.first_non_finite(), None, "{name}");
                assert!(report.connectedness.is_some() && report.balance.is_some(), "{name}: analysed");
            }
            (Err(e), Outcome::Refused(problem)) => assert_eq!(e.problem, problem, "{name}"),
            (got, wanted) => panic!("{name}: wanted {wanted:?}, got {:?}", got.map(|l| l.model.triangles.len())),
        }
    }
}

#[test]
fn a_figure_the_report_writes_anywhere_is_checked_for_being_finite() {
    let profile = PrintProfile::default();
    let (cube, triangles) = cuboid(DVec3::ZERO, DVec3::splat(10.0), 0);
    let text = obj(&cube, &triangles);
    let report =
        ModelReport::new("cube.obj", &load_bytes(text.as_bytes(), "cube.obj", &ImportOptions::default()), &profile);
    assert_eq!(report.first_non_finite(), None);
    // Figures deep in lists: a weak joint's position, a piece's centre, a thin spot.
    let mut joint = report.clone();
    let connectedness = joint.connectedness.as_mut().unwrap();
    connectedness.weak_joints.push(WeakJoint { kind: WeakJointKind::Point, position_mm: [0.0, f64::NAN, 0.0] });
    assert_eq!(
        joint.first_non_finite().map(|(path, _)| path),
        Some("connectedness.weak_joints[0].position_mm[1]".to_owned())
    );
    let mut piece = report.clone();
    piece.connectedness.as_mut().unwrap().group_list[0].centroid_mm[2] = f64::INFINITY;
    assert_eq!(
        piece.first_non_finite().map(|(path, _)| path),
        Some("connectedness.group_list[0].centroid_mm[2]".to_owned())
    );
    let mut thesis = report.clone();
    thesis.strength.as_mut().unwrap().drop_factor = f64::NAN;
    assert_eq!(thesis.first_non_finite().map(|(path, _)| path), Some("strength.drop_factor".to_owned()));
}
