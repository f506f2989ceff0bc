//! glTF import: Blender's glTF of a model against the OBJ it came from (the bundled pair in
//! `assets/gltf/`, and corpus Blocks models turned into glTF by Blender where it is installed), and
//! every kind of broken glTF refused with a clear error.

mod common;

use common::{assert_same_triangles, corpus_dir};
use printready_core::io::import::{
    AccessorUse, Format, ImportOptions, Loaded, Problem, load_bytes, load_path, read_raw_path,
};
use printready_core::report::ModelReport;
use printready_core::{Model, PrintProfile};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
}

fn load(path: &Path) -> Loaded {
    load_path(path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The three verdicts and the figures behind them.
fn verdicts(model: &Loaded, name: &str) -> (bool, bool, bool, usize) {
    let report = ModelReport::new(name, &Ok(model.clone()), &PrintProfile::default());
    let c = report.connectedness.unwrap();
    (c.approved, report.balance.unwrap().approved, report.strength.unwrap().approved, c.group_list.len())
}

/// Blender writes 32-bit floats: two readings of one model agree to their precision at the
/// model's largest coordinate, a few times over (a node's rotation rounds too).
fn float_precision(model: &Model) -> f64 {
    let (lo, hi) = model.bounds();
    lo.abs().max(hi.abs()).max_element() * 4.0 * f64::from(f32::EPSILON)
}

#[test]
fn blenders_gltf_and_glb_of_a_bundled_model_are_the_obj_model() {
    for (obj, gltf) in
        [("models/seesaw.obj", "gltf/seesaw.gltf"), ("models/leaning-tower.obj", "gltf/leaning-tower.glb")]
    {
        let (from_obj, from_gltf) = (load(&asset(obj)), load(&asset(gltf)));
        assert_eq!(from_gltf.format, Format::Gltf);
        assert_same_triangles(&from_obj.model, &from_gltf.model, float_precision(&from_obj.model));
        assert_eq!(verdicts(&from_obj, obj), verdicts(&from_gltf, gltf), "{gltf}");
        // The colours the OBJ's triangles have from its MTL are the glTF's base colours.
        let colours = |m: &Model| {
            let mut c: Vec<[u32; 3]> = m
                .triangles
                .iter()
                .filter_map(|t| t.material)
                .map(|i| m.materials[i as usize].color.map(|x| (x * 100.0).round() as u32))
                .collect();
            c.sort();
            c.dedup();
            c
        };
        assert_eq!(colours(&from_obj.model), colours(&from_gltf.model), "{gltf}");
    }
}

/// Blender's glTF of every Blocks OBJ in the corpus (made here, in a temporary folder, from the
/// OBJ's triangles as we read them): the same triangles within float precision and the same
/// verdicts as the OBJ. Blender is needed (installed by
/// `.ci/run`); without it the test says so and passes, except under CI.
#[test]
fn blenders_gltf_of_each_corpus_blocks_model_is_the_obj_model() {
    let Some(corpus) = corpus_dir() else { return };
    if Command::new("blender").arg("--version").output().is_err() {
        assert!(std::env::var("CI").is_err(), "blender is missing under CI");
        return eprintln!("blender not installed: the glTF pairs are not made");
    }
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("to_gltf.py");
    std::fs::write(
        &script,
        "import bpy, sys\n\
         obj, out = sys.argv[sys.argv.index('--') + 1:]\n\
         bpy.ops.wm.read_factory_settings(use_empty=True)\n\
         bpy.ops.wm.obj_import(filepath=obj)\n\
         bpy.ops.export_scene.gltf(filepath=out, export_format='GLB', export_normals=False, export_texcoords=False)\n",
    )
    .unwrap();
    let mut objs: Vec<PathBuf> = common::files_under(&corpus.join("blocks"), "obj");
    objs.sort();
    assert!(objs.len() >= 10, "{} Blocks models in the corpus", objs.len());
    for obj in &objs {
        let stem = obj.file_stem().unwrap().to_string_lossy().into_owned();
        let triangles = dir.path().join(format!("{stem}-triangles.obj"));
        triangulated_obj(obj, &triangles);
        let glb = dir.path().join(format!("{stem}.glb"));
        let made = Command::new("blender")
            .args(["-b", "--factory-startup", "-noaudio", "--python"])
            .arg(&script)
            .arg("--")
            .args([&triangles, &glb])
            .output()
            .unwrap();
        assert!(glb.exists(), "Blender made no glTF of {}: {}", obj.display(), String::from_utf8_lossy(&made.stdout));
        let name = obj.display().to_string();
        let (from_obj, from_glb) = (load(obj), load(&glb));
        assert_same_triangles(&from_obj.model, &from_glb.model, float_precision(&from_obj.model));
        assert_eq!(verdicts(&from_obj, &name), verdicts(&from_glb, &name), "{name}");
    }
}

/// The OBJ's triangles as we read them (its polygons triangulated), each part an object, written
/// as an OBJ of triangles: Blender would triangulate the polygons its own way.
fn triangulated_obj(obj: &Path, out: &Path) {
    use std::fmt::Write;
    let (raw, _, _) = read_raw_path(obj).unwrap();
    let mut text = String::new();
    for p in &raw.positions {
        let _ = writeln!(text, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for (part, name) in raw.parts.iter().enumerate() {
        let _ = writeln!(text, "o {name}");
        for (t, _) in raw.triangles.iter().zip(&raw.triangle_part).filter(|(_, p)| **p as usize == part) {
            let _ = writeln!(text, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
        }
    }
    std::fs::write(out, text).unwrap();
}

/// The bundled seesaw's glTF document and its buffer, to break one way or another.
fn seesaw() -> (Value, Vec<u8>) {
    let json = serde_json::from_str(&std::fs::read_to_string(asset("gltf/seesaw.gltf")).unwrap()).unwrap();
    (json, std::fs::read(asset("gltf/seesaw.bin")).unwrap())
}

/// `json` with its buffer in a data URI, read from memory: what is wrong with it.
fn problem(mut json: Value, bin: &[u8]) -> Problem {
    use base64::Engine;
    let encoded = base64::engine::general_purpose::STANDARD.encode(bin);
    json["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{encoded}"));
    match load_bytes(json.to_string().as_bytes(), "broken.gltf", &ImportOptions::default()) {
        Ok(_) => panic!("a broken glTF loaded: {json}"),
        Err(e) => e.problem,
    }
}

#[test]
fn a_gltf_with_its_buffer_in_a_data_uri_is_the_same_model() {
    use base64::Engine;
    let (mut json, bin) = seesaw();
    let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
    json["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{encoded}"));
    let from_memory = load_bytes(json.to_string().as_bytes(), "seesaw.gltf", &ImportOptions::default()).unwrap();
    assert_same_triangles(&load(&asset("gltf/seesaw.gltf")).model, &from_memory.model, 0.0);
}

#[test]
fn broken_gltf_files_each_give_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    // The buffer's file is not beside it.
    let (json, bin) = seesaw();
    std::fs::write(dir.path().join("alone.gltf"), json.to_string()).unwrap();
    let error = load_path(&dir.path().join("alone.gltf"), &ImportOptions::default()).unwrap_err();
    assert_eq!(error.to_string(), "the glTF file's buffer 0 is not there (seesaw.bin: there is no such file)");
    // Read from memory, the buffer's file is not looked for.
    let error = load_bytes(json.to_string().as_bytes(), "alone.gltf", &ImportOptions::default()).unwrap_err();
    assert!(matches!(error.problem, Problem::BufferMissing { buffer: 0, trouble: None, .. }), "{error}");

    // Shorter than the document says.
    let short = problem(json.clone(), &bin[..600]);
    assert_eq!(short, Problem::BufferTooShort { buffer: 0, needed: 648, found: 600 });
    // An accessor reading past its view.
    let mut past = json.clone();
    past["accessors"][0]["count"] = json!(1000);
    assert!(matches!(problem(past, &bin), Problem::AccessorOutOfRange { accessor: 0, length: 288, .. }));
    // A view reading past its buffer.
    let mut view = json.clone();
    view["bufferViews"][2]["byteOffset"] = json!(600);
    assert!(matches!(problem(view, &bin), Problem::AccessorOutOfRange { accessor: 2, end: 888, length: 648 }));
    // Positions that are not floats, corner numbers that are.
    let mut bytes_for_positions = json.clone();
    bytes_for_positions["accessors"][0]["componentType"] = json!(5121);
    let positions = AccessorUse::Positions;
    assert_eq!(problem(bytes_for_positions, &bin), Problem::AccessorType { accessor: 0, purpose: positions });
    let mut float_indices = json.clone();
    float_indices["accessors"][1]["componentType"] = json!(5126);
    let indices = AccessorUse::Indices;
    assert_eq!(problem(float_indices, &bin), Problem::AccessorType { accessor: 1, purpose: indices });
    // A sparse accessor.
    let mut sparse = json.clone();
    sparse["accessors"][0]["sparse"] =
        json!({"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}});
    assert_eq!(problem(sparse, &bin), Problem::SparseAccessor { accessor: 0 });
    // A corner number past the positions.
    let mut far = bin.clone();
    far[288..290].copy_from_slice(&500u16.to_le_bytes());
    assert!(matches!(problem(json.clone(), &far), Problem::BadReference { index: 500, count: 24, .. }));
    // A coordinate that is not a number.
    let mut nan = bin.clone();
    nan[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
    assert!(matches!(problem(json.clone(), &nan), Problem::NotFinite { .. }));
    // A reference to an accessor that is not there: the document is invalid.
    let mut dangling = json.clone();
    dangling["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    assert!(matches!(problem(dangling, &bin), Problem::Unreadable { format: Format::Gltf, .. }));
    // Nodes that are their own children.
    let mut cycle = json.clone();
    cycle["nodes"][0]["children"] = json!([0]);
    assert!(matches!(problem(cycle, &bin), Problem::Unreadable { .. } | Problem::NestedTooDeep { .. }));
    // A GLB cut short, and text that is neither.
    let glb = std::fs::read(asset("gltf/leaning-tower.glb")).unwrap();
    let cut = load_bytes(&glb[..glb.len() / 2], "cut.glb", &ImportOptions::default()).unwrap_err();
    assert!(matches!(cut.problem, Problem::Unreadable { format: Format::Gltf, .. }), "{cut}");
    let text = load_bytes(b"solid cube", "text.glb", &ImportOptions::default()).unwrap_err();
    assert!(text.to_string().starts_with("not a readable glTF file"), "{text}");
}

#[test]
fn a_node_tree_places_each_mesh_with_its_parents_transforms_and_mirroring_keeps_it_outward() {
    let (mut json, bin) = seesaw();
    // Both parts under a node that moves them 1 m up and mirrors them in X.
    json["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!({"children": [0, 1], "scale": [-1.0, 1.0, 1.0], "translation": [0.0, 1.0, 0.0]}));
    json["scenes"][0]["nodes"] = json!([2]);
    use base64::Engine;
    let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
    json["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{encoded}"));
    let moved = load_bytes(json.to_string().as_bytes(), "moved.gltf", &ImportOptions::default()).unwrap().model;
    let original = load(&asset("gltf/seesaw.gltf")).model;
    assert_eq!(moved.triangles.len(), original.triangles.len());
    assert!((moved.bounds().0.y - original.bounds().0.y - 1.0).abs() < 1e-6, "moved up 1 m");
    assert!(
        (moved.signed_volume() - original.signed_volume()).abs() < 1e-6 * original.signed_volume(),
        "still outward"
    );
}
