//! Sections: the union of overlapping outlines, and areas against trimesh as a peer.

mod common;

use common::{cuboid, load};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::volume::sections::{Cut, Side, Slicer};
use std::path::Path;

#[test]
fn overlapping_boxes_cut_through_the_overlap_give_the_area_of_the_union() {
    // Two 20 x 20 x 20 boxes overlapping by 10 x 20 x 10 (one shifted 10 along x and z).
    let (model, _) = load(&[cuboid([0.0; 3], [20.0; 3]), cuboid([10.0, 0.0, 10.0], [20.0; 3])]);
    let triangles = model.solid_triangles();
    let slicer = Slicer::new(&model.positions, &triangles);
    let section = slicer.section(Cut { axis: 1, offset: 7.0, side: Side::Above });
    assert_eq!(section.regions.len(), 1);
    let r = &section.regions[0];
    // 400 + 400 - 100, the overlap counted once; the L-shaped union's centroid is on the diagonal.
    assert!((r.area - 700.0).abs() < 1e-9, "{}", r.area);
    assert!((r.centroid.x - r.centroid.y).abs() < 1e-9);
    assert!((r.centroid.x - 15.0).abs() < 1e-9, "{:?}", r.centroid);
}

#[test]
fn a_plane_on_a_face_sees_the_side_it_looks_at() {
    // A 10 x 10 x 10 cube with a 4 x 4 arm from its face at x = 10.
    let (model, _) = load(&[cuboid([0.0; 3], [10.0; 3]), cuboid([10.0, 3.0, 3.0], [10.0, 4.0, 4.0])]);
    let triangles = model.solid_triangles();
    let slicer = Slicer::new(&model.positions, &triangles);
    let toward_arm = slicer.section(Cut { axis: 0, offset: 10.0, side: Side::Above });
    let toward_cube = slicer.section(Cut { axis: 0, offset: 10.0, side: Side::Below });
    assert!((toward_arm.area() - 16.0).abs() < 1e-9, "{}", toward_arm.area());
    assert!((toward_cube.area() - 100.0).abs() < 1e-9, "{}", toward_cube.area());
}

#[test]
fn section_areas_match_trimesh() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    let Ok(text) = std::fs::read_to_string(shared.join("sections.json")) else {
        assert!(std::env::var("CI").is_err(), "../shared/corpus/sections.json is missing");
        eprintln!("skipped: ../shared/corpus/sections.json is not there");
        return;
    };
    let peer: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut compared = 0;
    for (file, axes) in peer["models"].as_object().unwrap() {
        let model = load_path(&shared.join(file), &ImportOptions::default()).unwrap().model;
        let triangles = model.solid_triangles();
        let slicer = Slicer::new(&model.positions, &triangles);
        for (file_axis, name) in ["x", "y", "z"].iter().enumerate() {
            // The file's axis in the internal frame: a rotation, so it is one internal axis, maybe reversed.
            let mut direction = [0.0; 3];
            direction[file_axis] = 1.0;
            let internal = model.up.to_internal(glam::DVec3::from_array(direction)).to_array();
            let axis = (0..3).find(|&a| internal[a] != 0.0).unwrap();
            for plane in axes[name].as_array().unwrap() {
                let offset = plane["offset"].as_f64().unwrap() * internal[axis];
                let expected = plane["area"].as_f64().unwrap();
                let area = slicer.section(Cut { axis, offset, side: Side::Above }).area();
                assert!(
                    (area - expected).abs() <= 1e-3 * expected.max(1e-12),
                    "{file} {name} = {offset}: {area} against trimesh's {expected}"
                );
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 4 * 3 * 20);
}
