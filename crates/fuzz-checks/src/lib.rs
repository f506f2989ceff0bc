//! What the fuzz targets check of each input, one function a target. `fuzz/` (cargo-fuzz, outside
//! the workspace) feeds them libFuzzer's inputs; `tests/regressions.rs` feeds them every input that
//! ever failed one (the fuzzers' finds and extremes tried by hand), kept in `regressions/<target>/`. Each panics where printready breaks a
//! promise: a reader panicking or giving a model with non-finite or dangling corners, an error
//! without a reason, an analysis giving a figure that is not a number, a refused correction that
//! changed the model, an undo that does not give the model back, a union with open edges.

use printready_core::edit::corrections::{Correction, History};
use printready_core::edit::suggestions::suggest;
use printready_core::io::import::{ImportError, ImportOptions, Loaded, load_bytes, load_path};
use printready_core::report::{ModelFacts, ModelReport};
use printready_core::volume::union::union_of_shells;
use printready_core::{Model, PrintProfile};
use std::sync::LazyLock;

/// What a target checks of one input.
pub type Check = fn(&[u8]);

/// The targets by name, as `fuzz/fuzz_targets/` and `regressions/` name them.
pub const TARGETS: [(&str, Check); 8] = [
    ("obj", obj),
    ("obj_mtl", obj_with_mtl),
    ("stl", stl),
    ("ply", ply),
    ("threemf", threemf),
    ("gltf", gltf),
    ("profile", profile),
    ("mesh", mesh),
];

/// The solid's cells in the analyses of a fuzzed input: few, so the analyses take milliseconds
/// (the profile target ran 168 inputs a second). The same code runs as at full resolution, on
/// coarser cells.
const QUICK_CELLS: u64 = 20_000;

/// The OBJ reader, without its MTL: any bytes.
pub fn obj(data: &[u8]) {
    check_loaded(&load_bytes(data, "fuzz.obj", &ImportOptions::default()));
}

/// The STL reader, ASCII and binary (it tells them apart itself): any bytes.
pub fn stl(data: &[u8]) {
    check_loaded(&load_bytes(data, "fuzz.stl", &ImportOptions::default()));
}

/// The PLY reader, ASCII and binary: any bytes.
pub fn ply(data: &[u8]) {
    check_loaded(&load_bytes(data, "fuzz.ply", &ImportOptions::default()));
}

/// The 3MF reader (a zip of XML, its objects placed through components): any bytes.
pub fn threemf(data: &[u8]) {
    check_loaded(&load_bytes(data, "fuzz.3mf", &ImportOptions::default()));
}

/// The glTF reader, JSON and binary (GLB) alike, its buffers in data URIs or the GLB's chunk:
/// any bytes.
pub fn gltf(data: &[u8]) {
    check_loaded(&load_bytes(data, "fuzz.glb", &ImportOptions::default()));
}

/// The OBJ reader with its MTL: the input is the OBJ, a NUL byte, then the MTL (an OBJ with a NUL
/// is refused, so the split hides no OBJ). The OBJ names the MTL; both are files in a folder, as
/// the app reads them.
pub fn obj_with_mtl(data: &[u8]) {
    static FOLDER: LazyLock<tempfile::TempDir> = LazyLock::new(|| tempfile::tempdir().expect("a temporary folder"));
    let (obj, mtl) = match data.iter().position(|&b| b == 0) {
        Some(nul) => (&data[..nul], &data[nul + 1..]),
        None => (data, &[][..]),
    };
    let obj_path = FOLDER.path().join("fuzz.obj");
    std::fs::write(&obj_path, [b"mtllib fuzz.mtl\n", obj].concat()).expect("the OBJ written");
    std::fs::write(FOLDER.path().join("fuzz.mtl"), mtl).expect("the MTL written");
    check_loaded(&load_path(&obj_path, &ImportOptions::default()));
}

/// The print-profile reader: any text. A profile it accepts must be usable: the analyses of a
/// box with it give finite figures (with the solid's cells capped lower still, the rest as read).
pub fn profile(data: &[u8]) {
    /// A box twice as tall as it is wide, standing on the floor.
    static BOX: LazyLock<Loaded> = LazyLock::new(|| {
        let obj = "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 2 0\nv 1 2 0\nv 1 2 1\nv 0 2 1\n\
                   f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
        load_bytes(obj.as_bytes(), "box.obj", &ImportOptions::default()).expect("the box loads")
    });
    let Ok(text) = std::str::from_utf8(data) else { return };
    match PrintProfile::from_toml(text) {
        Ok(profile) => {
            let quick = PrintProfile { max_solid_cells: profile.max_solid_cells.min(QUICK_CELLS), ..profile.clone() };
            let report = ModelReport::new("box.obj", &Ok(BOX.clone()), &quick);
            assert_eq!(report.first_non_finite(), None, "{profile:?}");
        }
        Err(message) => assert!(!message.trim().is_empty(), "an error without a reason"),
    }
}

/// Any mesh that loads, through all three analyses, the suggested fixes and one correction of
/// every kind, the solid export's union, then back by undo and forward by redo. The input: a
/// byte choosing OBJ (even) or STL (odd), seven bytes of correction parameters, then the file.
pub fn mesh(data: &[u8]) {
    let Some((&[format, a, b, c, d, e, f, g], file)) = data.split_first_chunk::<8>() else { return };
    let name = if format % 2 == 0 { "fuzz.obj" } else { "fuzz.stl" };
    let Ok(loaded) = load_bytes(file, name, &ImportOptions::default()) else { return };
    let profile = PrintProfile { max_solid_cells: QUICK_CELLS, ..PrintProfile::default() };
    let report = ModelReport::new(name, &Ok(loaded.clone()), &profile);
    assert_eq!(report.first_non_finite(), None);
    let (Some(connectedness), Some(balance), Some(strength)) =
        (&report.connectedness, &report.balance, &report.strength)
    else {
        panic!("a model that loaded has all three analyses");
    };

    let original = loaded.model.clone();
    let (lo, hi) = original.bounds();
    let size = (hi - lo).max_element();
    let fraction = |byte: u8| f64::from(byte) / 255.0;
    let vertex = |byte: u8| original.positions[usize::from(byte) * original.positions.len() / 256];
    let mut corrections: Vec<Correction> =
        suggest(&original, connectedness, balance, strength, &profile).into_iter().map(|s| s.correction).collect();
    corrections.extend([
        Correction::DeleteComponent { triangle: usize::from(a) * original.triangles.len() / 256 },
        Correction::FlattenGround { fraction: fraction(b) },
        Correction::AddPedestal { height: size * fraction(c) },
        Correction::AddStrut { from: vertex(d), to: vertex(e), radius: size * fraction(f) / 10.0 },
        Correction::Thicken { centre: vertex(g), radius: size * fraction(f), amount: size * fraction(c) / 10.0 },
    ]);

    let mut model = original.clone();
    let mut history = History::default();
    for correction in corrections {
        let before = model.clone();
        match history.apply(&mut model, correction) {
            Ok(()) => check_model(&model),
            Err(e) => {
                assert!(!e.to_string().is_empty(), "an error without a reason");
                assert_eq!(model, before, "a refused correction changed the model");
            }
        }
    }
    let corrected = Loaded { model: model.clone(), ..loaded };
    let report = ModelReport::new(name, &Ok(corrected.clone()), &profile);
    assert_eq!(report.first_non_finite(), None, "after the corrections");

    if let Ok(union) = union_of_shells(&corrected.model, &profile) {
        check_model(&union.model);
        // Open edges are what a slicer must repair. Bodies of the union touching along an edge
        // share it four ways (topologically non-manifold), which PrusaSlicer and admesh take as
        // manifold with nothing to repair (checked on the input kept as `mesh/union-non-manifold`).
        let facts = ModelFacts::new(&union.model, &profile);
        assert_eq!(facts.boundary_edges, 0, "the union has open edges");
    }

    while history.undo(&mut model) {}
    assert_eq!(model, original, "undoing every correction does not give the model back");
    while history.redo(&mut model) {}
    assert_eq!(model, corrected.model, "redoing every correction does not give the corrected model");
}

/// A load's outcome: an error that says why, or a model that keeps the core's promises, with
/// finite facts. (The analyses are the mesh target's: here they would slow the readers' fuzzing
/// tenfold.)
fn check_loaded(loaded: &Result<Loaded, ImportError>) {
    match loaded {
        Ok(loaded) => {
            check_model(&loaded.model);
            assert_eq!(ModelFacts::new(&loaded.model, &PrintProfile::default()).first_non_finite(), None);
        }
        Err(e) => assert!(!e.to_string().trim().is_empty(), "an error without a reason"),
    }
}

/// The core's promises of a model: triangles, finite positions, every corner among them.
fn check_model(model: &Model) {
    assert!(!model.triangles.is_empty(), "a model without triangles");
    assert!(model.positions.iter().all(|p| p.is_finite()), "a position is not finite");
    let n = model.positions.len() as u32;
    assert!(model.triangles.iter().all(|t| t.vertices.iter().all(|&v| v < n)), "a corner index is out of range");
}
