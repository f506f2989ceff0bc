//! Test models in the Blocks OBJ layout (one `o` per primitive, corners never shared across
//! primitives, a `vn` per face, a `vt` per corner), one model unit a millimetre.

#![allow(dead_code)] // each test binary uses part of this

use std::fmt::Write;

/// Writes primitives given as polygons (lists of corners, counter-clockwise from outside).
pub fn blocks_obj(primitives: &[Vec<Vec<[f64; 3]>>]) -> String {
    let mut out = String::new();
    let (mut v, mut vt) = (0, 0);
    for (p, faces) in primitives.iter().enumerate() {
        writeln!(out, "o primitive{p}").unwrap();
        for (n, face) in faces.iter().enumerate() {
            for c in face {
                writeln!(out, "v {} {} {}", c[0], c[1], c[2]).unwrap();
                writeln!(out, "vt 0 0").unwrap();
            }
            writeln!(out, "vn 0 1 0").unwrap();
            let corners: Vec<String> =
                (0..face.len()).map(|k| format!("{}/{}/{}", v + k + 1, vt + k + 1, n + 1)).collect();
            writeln!(out, "f {}", corners.join(" ")).unwrap();
            v += face.len();
            vt += face.len();
        }
    }
    out
}

pub fn cuboid(min: [f64; 3], size: [f64; 3]) -> Vec<Vec<[f64; 3]>> {
    let c = |i: usize| [0, 1, 2].map(|a| min[a] + size[a] * ((i >> a) & 1) as f64);
    [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
        .iter()
        .map(|q| q.iter().map(|&i| c(i)).collect())
        .collect()
}

/// Loads primitives as a model, with a profile that prints it at its own size (1 unit = 1 mm).
pub fn load(primitives: &[Vec<Vec<[f64; 3]>>]) -> (printready_core::Model, printready_core::PrintProfile) {
    use printready_core::io::import::{ImportOptions, load_bytes};
    let text = blocks_obj(primitives);
    let model = load_bytes(text.as_bytes(), "test.obj", &ImportOptions::default()).unwrap().model;
    let profile = printready_core::PrintProfile { target_size_mm: model.opened_extent, ..Default::default() };
    (model, profile)
}

/// The shared corpus beside the project (`../shared/corpus`, or `PRINTREADY_CORPUS`), never
/// copied into it: absent, a test says so and passes, except under CI, where it fails.
pub fn corpus_dir() -> Option<std::path::PathBuf> {
    let dir = std::env::var_os("PRINTREADY_CORPUS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"));
    if dir.join("expected.json").is_file() {
        return Some(dir);
    }
    assert!(std::env::var("CI").is_err(), "corpus missing at {} under CI", dir.display());
    eprintln!("corpus absent at {}: corpus tests skipped", dir.display());
    None
}
