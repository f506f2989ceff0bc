//! Corrections and their undo, on DESIGN.md's test models and on random sequences.

mod common;

use common::{cuboid, load};
use glam::DVec3;
use printready_core::analysis::balance;
use printready_core::analysis::connectedness;
use printready_core::edit::corrections::{Correction, History};
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile};
use proptest::prelude::*;

fn leaning_tower() -> (Model, PrintProfile) {
    load(&(0..5).map(|i| cuboid([12.0 * i as f64, 30.0 * i as f64, 0.], [30.; 3])).collect::<Vec<_>>())
}

fn floating_roof() -> (Model, PrintProfile) {
    load(&[
        cuboid([0., 0., 0.], [6., 50., 6.]),
        cuboid([54., 0., 0.], [6., 50., 6.]),
        cuboid([0., 50., 0.], [60., 6., 6.]),
        cuboid([-5., 60., -10.], [70., 3., 26.]),
    ])
}

#[test]
fn a_pedestal_makes_the_leaning_tower_stand_in_one_piece() {
    let (mut model, profile) = leaning_tower();
    let before = model.signed_volume();
    let mut history = History::default();
    history.apply(&mut model, Correction::AddPedestal { height: 10.0 }).unwrap();
    assert!(model.topology().closed, "a closed input stays closed");
    // The pedestal's own volume: its footprint hull times its height (and a hair of overlap).
    assert!(model.signed_volume() > before, "the pedestal is turned outward");
    let solid = Solid::build(&model, &profile);
    let b = balance::analyse(&model, &solid, &profile);
    assert!(b.approved, "{b:?}");
    let c = connectedness::analyse(&model, &solid, &profile);
    assert!(c.approved, "{c:?}");
    assert_eq!(model.opened_extent, leaning_tower().0.opened_extent, "the print scale does not change");
}

#[test]
fn a_strut_joins_the_floating_roof_to_its_frame() {
    let (mut model, profile) = floating_roof();
    let c = connectedness::analyse(&model, &Solid::build(&model, &profile), &profile);
    assert_eq!(c.groups, 2);
    let edges = model.topology();
    let mut history = History::default();
    let strut =
        Correction::AddStrut { from: DVec3::new(30.0, 56.0, 3.0), to: DVec3::new(30.0, 60.0, 3.0), radius: 2.0 };
    history.apply(&mut model, strut).unwrap();
    assert_eq!(model.topology(), edges, "the strut is closed and adds no open or shared edge");
    let c = connectedness::analyse(&model, &Solid::build(&model, &profile), &profile);
    assert_eq!(c.groups, 1, "{c:?}");
}

#[test]
fn flattening_the_ground_grows_the_contact_area() {
    // A cube standing on one corner's edge is approximated by a wedge-footed block: a 20 mm cube
    // on a 2 x 20 x 20 rib.
    let (mut model, profile) = load(&[cuboid([9., 0., 0.], [2., 5., 20.]), cuboid([0., 5., 0.], [20., 20., 20.])]);
    let area = |m: &Model| balance::analyse(m, &Solid::build(m, &profile), &profile).contact_area_mm2;
    let before = area(&model);
    let mut history = History::default();
    history.apply(&mut model, Correction::FlattenGround { fraction: 0.3 }).unwrap();
    assert!(area(&model) > before * 5.0, "{} -> {}", before, area(&model));
    assert!(model.topology().closed);
}

#[test]
fn thicken_pushes_a_thin_post_outward() {
    let (mut model, _) = load(&[cuboid([0., 0., 0.], [60., 5., 60.]), cuboid([29.8, 5., 29.8], [0.4, 60., 0.4])]);
    let width = |m: &Model| {
        let post: Vec<DVec3> = m.positions.iter().filter(|p| p.y > 30.0).copied().collect();
        post.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max)
            - post.iter().map(|p| p.x).fold(f64::INFINITY, f64::min)
    };
    let mut history = History::default();
    let thicken = Correction::Thicken { centre: DVec3::new(30.0, 65.0, 30.0), radius: 40.0, amount: 1.0 };
    history.apply(&mut model, thicken).unwrap();
    assert!(width(&model) > 0.8, "post top {} mm wide", width(&model));
}

/// The exact corner coordinates of the triangles `keep` picks, sorted: equal sets of triangles
/// compare equal whatever their order and numbering.
fn triangle_coordinates(m: &Model, keep: &dyn Fn(usize) -> bool) -> Vec<[[u64; 3]; 3]> {
    let mut set: Vec<[[u64; 3]; 3]> = (0..m.triangles.len())
        .filter(|&t| keep(t))
        .map(|t| m.triangles[t].vertices.map(|v| m.positions[v as usize].to_array().map(f64::to_bits)))
        .collect();
    set.sort();
    set
}

#[test]
fn deleting_a_component_removes_exactly_its_triangles() {
    let (mut model, _) = floating_roof();
    let original = model.clone();
    let (component_of, count) = connectedness::vertex_components(&model);
    let roof_triangle = model.triangles.iter().position(|t| model.parts[t.part as usize] == "primitive3").unwrap();
    let doomed = component_of[roof_triangle];
    let expected = triangle_coordinates(&model, &|t| component_of[t] != doomed);
    let mut history = History::default();
    history.apply(&mut model, Correction::DeleteComponent { triangle: roof_triangle }).unwrap();
    assert_eq!(triangle_coordinates(&model, &|_| true), expected);
    assert_eq!(connectedness::vertex_components(&model).1, count - 1);
    history.undo(&mut model);
    assert_eq!(model, original);
}

fn correction() -> impl Strategy<Value = Correction> {
    let point = (-20.0..80.0f64, -10.0..70.0f64, -20.0..30.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    prop_oneof![
        (0usize..400).prop_map(|triangle| Correction::DeleteComponent { triangle }),
        (0.01..0.99f64).prop_map(|fraction| Correction::FlattenGround { fraction }),
        (0.5..20.0f64).prop_map(|height| Correction::AddPedestal { height }),
        (point.clone(), point.clone(), 0.5..5.0f64).prop_map(|(from, to, radius)| Correction::AddStrut {
            from,
            to,
            radius
        }),
        (point, 1.0..40.0f64, 0.1..3.0f64).prop_map(|(centre, radius, amount)| Correction::Thicken {
            centre,
            radius,
            amount
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn undoing_every_correction_gives_back_the_model(corrections in prop::collection::vec(correction(), 1..12)) {
        let (original, _) = floating_roof();
        let mut model = original.clone();
        let mut history = History::default();
        let mut applied = 0;
        for c in corrections {
            let before = model.clone();
            match history.apply(&mut model, c) {
                Ok(()) => {
                    applied += 1;
                    // Redo after undo gives the model as it was before the undo.
                    let after = model.clone();
                    prop_assert!(history.undo(&mut model));
                    prop_assert_eq!(&model, &before);
                    prop_assert!(history.redo(&mut model));
                    prop_assert_eq!(&model, &after);
                }
                Err(_) => prop_assert_eq!(&model, &before, "a refused correction changes nothing"),
            }
        }
        // A saved and restored history undoes the same way.
        let saved = serde_json::to_string(&(&history, &model)).unwrap();
        let (mut restored_history, mut restored_model): (History, Model) = serde_json::from_str(&saved).unwrap();
        for _ in 0..applied {
            prop_assert!(history.undo(&mut model));
            prop_assert!(restored_history.undo(&mut restored_model));
        }
        prop_assert!(!history.can_undo());
        prop_assert_eq!(&model, &original);
        prop_assert_eq!(&restored_model, &original);
    }
}

#[test]
fn a_closed_input_stays_closed_through_every_correction() {
    let (original, _) = load(&[cuboid([0.; 3], [20.; 3]), cuboid([40., 0., 0.], [20.; 3])]);
    assert!(original.topology().closed);
    let corrections = [
        Correction::DeleteComponent { triangle: 0 },
        Correction::FlattenGround { fraction: 0.2 },
        Correction::AddPedestal { height: 5.0 },
        Correction::AddStrut { from: DVec3::new(10.0, 10.0, 10.0), to: DVec3::new(50.0, 10.0, 10.0), radius: 2.0 },
        Correction::Thicken { centre: DVec3::new(10.0, 20.0, 10.0), radius: 8.0, amount: 1.0 },
    ];
    for correction in corrections {
        let mut model = original.clone();
        History::default().apply(&mut model, correction.clone()).unwrap();
        assert!(model.topology().closed, "{correction:?}");
        assert!(model.signed_volume() > 0.0, "{correction:?}");
    }
}

#[test]
fn deleting_a_component_of_a_blocks_corpus_model() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/corpus/blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-horse/poly-horse.obj");
    if !path.is_file() {
        assert!(std::env::var("CI").is_err(), "corpus missing under CI");
        eprintln!("corpus absent: test skipped");
        return;
    }
    let original = printready_core::io::import::load_path(&path, &Default::default()).unwrap().model;
    let (component_of, count) = connectedness::vertex_components(&original);
    // The last triangle's component: any will do, this one is not the first.
    let victim = original.triangles.len() - 1;
    let expected = triangle_coordinates(&original, &|t| component_of[t] != component_of[victim]);
    let mut model = original.clone();
    let mut history = History::default();
    history.apply(&mut model, Correction::DeleteComponent { triangle: victim }).unwrap();
    assert_eq!(triangle_coordinates(&model, &|_| true), expected);
    assert_eq!(connectedness::vertex_components(&model).1, count - 1);
    history.undo(&mut model);
    assert_eq!(model, original);
}
