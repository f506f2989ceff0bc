//! The shared corpus of real models, checked against trimesh's figures in `expected.json`.
//!
//! The corpus lives beside the project at `../shared/corpus` (or `PRINTREADY_CORPUS`); it is never
//! copied into the repository. Absent, the test says so and passes, except under CI.

mod common;

use common::corpus_dir;
use printready_core::PrintProfile;
use printready_core::analysis::strength::MESHED_ENOUGH;
use printready_core::io::import::{ImportOptions, load_path, read_raw_path};
use printready_core::mesh::axes::UpAxis;
use printready_core::mesh::topology::Topology;
use printready_core::report::ModelFacts;
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// What trimesh computes: positions merged when equal after rounding to 8 decimals, every
/// triangle kept (duplicates and zero-area ones too). Returns (vertices, boundary, non-manifold).
fn trimesh_way(path: &Path) -> (usize, usize, usize) {
    let (raw, _, _) = read_raw_path(path).unwrap();
    let mut merged: HashMap<[i64; 3], u32> = HashMap::new();
    let remap: Vec<u32> = raw
        .positions
        .iter()
        .map(|p| {
            let key = p.to_array().map(|x| (x * 1e8).round() as i64);
            let next = merged.len() as u32;
            *merged.entry(key).or_insert(next)
        })
        .collect();
    let triangles: Vec<[u32; 3]> = raw.triangles.iter().map(|t| t.map(|v| remap[v as usize])).collect();
    let topology = Topology::of(&triangles);
    let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    (used.len(), topology.boundary_edges, topology.nonmanifold_edges)
}

#[test]
fn every_corpus_model_matches_trimesh() {
    let Some(dir) = corpus_dir() else { return };
    let expected: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("expected.json")).unwrap()).unwrap();
    let models = expected["models"].as_object().unwrap();
    let mut failures = Vec::new();
    for (name, facts) in models {
        let up: UpAxis = facts["up"].as_str().unwrap().parse().unwrap();
        let loaded = match load_path(&dir.join(name), &ImportOptions { up: Some(up) }) {
            Ok(l) => l,
            Err(e) => {
                failures.push(format!("{name}: does not load: {e}"));
                continue;
            }
        };
        let got = ModelFacts::new(&loaded.model, &PrintProfile::default());
        let c = loaded.model.cleanup;
        let int = |key: &str| facts[key].as_u64().unwrap() as usize;
        let (vertices, boundary, nonmanifold) = trimesh_way(&dir.join(name));
        let (_, components) = printready_core::analysis::connectedness::vertex_components(&loaded.model);
        let mut pairs = vec![
            ("triangles", got.cleanup.triangles_read, int("raw_faces")),
            ("components", components, int("bodies_edge")),
            ("vertices the trimesh way", vertices, int("merged_verts")),
            ("boundary_edges the trimesh way", boundary, int("boundary_edges")),
            ("nonmanifold_edges the trimesh way", nonmanifold, int("nonmanifold_edges")),
        ];
        // Our own figures differ from trimesh's on purpose in two ways: DESIGN.md welds within
        // 1e-8 of the bounding-box diagonal (trimesh rounds to 8 decimals, so a large model keeps
        // near-equal points apart), and duplicate and zero-area triangles are ignored, where
        // trimesh counts their edges again (a duplicated triangle makes its edges non-manifold).
        // Where the clean-up changed nothing and the model is small enough for both tolerances to
        // agree, the figures must be equal.
        let diagonal = (0..3).map(|a| (got.bounds_max[a] - got.bounds_min[a]).powi(2)).sum::<f64>().sqrt();
        if c.duplicate_triangles == 0 && c.degenerate_triangles == 0 && diagonal <= 1.0 {
            pairs.push(("vertices", got.vertices, int("merged_verts")));
            pairs.push(("boundary_edges", got.boundary_edges, int("boundary_edges")));
            pairs.push(("nonmanifold_edges", got.nonmanifold_edges, int("nonmanifold_edges")));
        } else if got.vertices > vertices {
            // Welding more only ever lowers the count.
            failures.push(format!("{name}: {} vertices, more than trimesh's {vertices}", got.vertices));
        }
        for (what, ours, theirs) in pairs {
            if ours != theirs {
                failures.push(format!(
                    "{name}: {what} {ours}, trimesh {theirs} (duplicates {}, degenerate {}, sheet {})",
                    c.duplicate_triangles, c.degenerate_triangles, c.sheet_triangles
                ));
            }
        }
        let extents: Vec<f64> = facts["extents"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        for (axis, theirs) in extents.iter().enumerate() {
            let ours = got.bounds_max[axis] - got.bounds_min[axis];
            if !close(ours, *theirs) {
                failures.push(format!("{name}: extent {axis} {ours}, trimesh {theirs}"));
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

/// Strength on every corpus model: it finishes, every figure is finite, every thin region is
/// under the minimum feature, the weakest sections and places come weakest first, and the verdict
/// is the deciding safety factor's.
#[test]
fn every_corpus_model_gets_a_sound_strength_report() {
    let Some(dir) = corpus_dir() else { return };
    let expected: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("expected.json")).unwrap()).unwrap();
    let profile = PrintProfile::default();
    for (name, facts) in expected["models"].as_object().unwrap() {
        let up: UpAxis = facts["up"].as_str().unwrap().parse().unwrap();
        let model = load_path(&dir.join(name), &ImportOptions { up: Some(up) }).unwrap().model;
        let solid = printready_core::volume::solid::Solid::build(&model, &profile);
        let report = printready_core::analysis::strength::analyse(&model, &solid, &profile);
        let min_feature = 2.0 * profile.nozzle_mm;
        assert!(report.thin_regions.iter().all(|t| t.thickness_mm <= min_feature), "{name}");
        assert!(report.min_thickness_mm.is_none_or(|t| t.is_finite() && t >= 0.0), "{name}");
        let factors: Vec<f64> = report.weakest_sections.iter().map(|w| w.safety_factor).collect();
        assert!(factors.iter().all(|f| f.is_finite() && *f > 0.0), "{name}: {factors:?}");
        assert!(factors.windows(2).all(|w| w[0] <= w[1]), "{name}: {factors:?}");
        assert_eq!(report.min_safety_factor, factors.first().copied(), "{name}");
        assert!(report.thesis.max_weakness.is_finite(), "{name}");
        // Where the solve converged on a mesh that holds the solid, the verdict goes by it or by a
        // weaker section too narrow or too thin for its mesh; elsewhere by the sections.
        let deciding = report.deciding.as_ref().map(|d| d.safety_factor());
        match report.finite_elements.as_ref() {
            Some(fe) => {
                let places: Vec<f64> = fe.weakest_places.iter().map(|p| p.safety_factor).collect();
                assert!(places.iter().all(|f| f.is_finite() && *f > 0.0), "{name}: {places:?}");
                assert!(places.windows(2).all(|w| w[0] <= w[1]), "{name}: {places:?}");
                assert_eq!(fe.min_safety_factor, places.first().copied(), "{name}");
                // Every cell the elements hold is drawn, and an element draws its empty cells too.
                assert!(
                    fe.solid_drawn >= fe.solid_meshed,
                    "{name}: {} drawn, {} held",
                    fe.solid_drawn,
                    fe.solid_meshed
                );
                if fe.converged && fe.solid_meshed >= MESHED_ENOUGH {
                    assert!(deciding.is_none_or(|d| places.first().is_none_or(|&f| d <= f)), "{name}: {deciding:?}");
                } else {
                    assert_eq!(deciding, report.min_safety_factor, "{name}: the sections decide");
                }
            }
            None => assert_eq!(deciding, report.min_safety_factor, "{name}: the sections decide"),
        }
        assert_eq!(report.approved, report.thin_regions.is_empty() && deciding.is_none_or(|f| f >= 1.0), "{name}");
    }
}
