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

/// Asserts that two models have the same solid triangles, corner for corner within `tolerance`,
/// whatever their order and whichever corner each starts at. Vertices of either model within
/// `tolerance` of each other count as one corner: a model read from 32-bit floats may keep apart
/// two points that 64-bit coordinates welded.
pub fn assert_same_triangles(a: &printready_core::Model, b: &printready_core::Model, tolerance: f64) {
    use glam::DVec3;
    use std::collections::HashMap;
    let cell = |p: DVec3| (p / tolerance.max(1e-12)).floor().as_i64vec3().to_array();
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (i, p) in b.positions.iter().enumerate() {
        grid.entry(cell(*p)).or_default().push(i as u32);
    }
    // The first of `b`'s vertices within `tolerance` of `p`: the corner `p` is.
    let corner = |p: DVec3| {
        let [x, y, z] = cell(p);
        let near =
            (-1..=1).flat_map(|dx| (-1..=1).flat_map(move |dy| (-1..=1).map(move |dz| [x + dx, y + dy, z + dz])));
        near.flat_map(|c| grid.get(&c).into_iter().flatten())
            .copied()
            .filter(|&i| b.positions[i as usize].distance(p) <= tolerance)
            .min()
            .unwrap_or_else(|| panic!("no vertex of the second model within {tolerance} of {p}"))
    };
    let canonical = |t: [u32; 3]| {
        let k = (0..3).min_by_key(|&k| t[k]).unwrap();
        [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
    };
    let corners = |m: &printready_core::Model| -> Vec<[u32; 3]> {
        let mut triangles: Vec<[u32; 3]> =
            m.solid_triangles().iter().map(|t| canonical(t.map(|v| corner(m.positions[v as usize])))).collect();
        triangles.sort_unstable();
        triangles
    };
    let (in_a, in_b) = (corners(a), corners(b));
    assert_eq!(in_a.len(), in_b.len(), "solid triangles");
    let in_b_set: std::collections::HashSet<[u32; 3]> = in_b.iter().copied().collect();
    let missing: Vec<_> = in_a.iter().filter(|t| !in_b_set.contains(*t)).collect();
    if let Some(first) = missing.first() {
        let at = first.map(|v| b.positions[v as usize]);
        panic!("{} triangles of the first model are not in the second, one at {at:?}", missing.len());
    }
}

/// The files under `dir`, at any depth, whose extension is `ext`.
pub fn files_under(dir: &std::path::Path, ext: &str) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            found.extend(files_under(&path, ext));
        } else if path.extension().is_some_and(|e| e == ext) {
            found.push(path);
        }
    }
    found
}
