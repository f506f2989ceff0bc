//! The class library over `assets/class/`, a class folder in Open Blocks' layout (three save
//! folders, two of Blocks' auto-saves, a loose STL, a glTF and a GLB): one entry per model, named
//! by its folder, with Blocks' thumbnail; the save's two OBJs the same model.

mod common;

use common::assert_same_triangles;
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::io::library::{Kind, Verdicts, find_models, remember_verdicts, rendered_thumbnail};
use printready_core::report::ModelReport;
use printready_core::{Model, PrintProfile};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

fn class() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/class")
}

/// `from` copied to `to`; the files of `order` written a minute apart in that order, an hour ago,
/// the rest as they are copied.
fn copy_class(from: &Path, to: &Path, order: &[&str]) {
    for entry in std::fs::read_dir(from).unwrap().map(|e| e.unwrap().path()) {
        let target = to.join(entry.file_name().unwrap());
        if entry.is_dir() {
            std::fs::create_dir_all(&target).unwrap();
            copy_class(&entry, &target, &[]);
        } else {
            std::fs::copy(&entry, &target).unwrap();
        }
    }
    let an_hour_ago = SystemTime::now() - Duration::from_secs(3600);
    let set = |path: &Path, at: SystemTime| File::options().write(true).open(path).unwrap().set_modified(at).unwrap();
    for (minutes, file) in order.iter().enumerate() {
        set(&to.join(file), an_hour_ago + Duration::from_secs(60 * (minutes as u64 + 1)));
    }
}

#[test]
fn a_class_folder_gives_one_entry_per_model_named_by_its_folder_newest_first() {
    let dir = tempfile::tempdir().unwrap();
    // Saved in this order: the roof, the glTF slide, the seesaw (both OBJs), the tower, the STL, the GLB.
    let order = [
        "Floating roof/model.obj",
        "Floating roof/model-triangulated.obj",
        "slide.gltf",
        "Seesaw/model.obj",
        "Seesaw/model-triangulated.obj",
        "Seesaw/model.gltf",
        "Leaning tower/model.obj",
        "Leaning tower/model-triangulated.obj",
        "Leaning tower/model.gltf",
        "thin-wall.stl",
        "overhang.glb",
        "Autosave/Autosave_2026-12-15_10-42-07/model.obj",
        "Autosave/Autosave_2026-12-15_10-47-31/model.obj",
    ];
    copy_class(&class(), dir.path(), &order);
    let library = find_models(&[dir.path().to_path_buf()]);
    let listed: Vec<(&str, Kind, &str, bool)> = library
        .models
        .iter()
        .map(|m| {
            let file = m.file.strip_prefix(dir.path()).unwrap().to_str().unwrap();
            (m.name.as_str(), m.kind, file, m.thumbnail.is_some())
        })
        .collect();
    assert_eq!(
        listed,
        [
            ("overhang.glb", Kind::File, "overhang.glb", false),
            ("thin-wall.stl", Kind::File, "thin-wall.stl", false),
            ("Leaning tower", Kind::BlocksSave, "Leaning tower/model-triangulated.obj", true),
            ("Seesaw", Kind::BlocksSave, "Seesaw/model-triangulated.obj", true),
            ("slide.gltf", Kind::File, "slide.gltf", false),
            ("Floating roof", Kind::BlocksSave, "Floating roof/model-triangulated.obj", true),
        ]
    );
    let seesaw = library.models.iter().find(|m| m.name == "Seesaw").unwrap();
    assert_eq!(seesaw.thumbnail.as_deref(), Some(dir.path().join("Seesaw/thumbnail.png").as_path()));
    // Blocks' auto-saves apart, newest first, named by their time.
    let autosaves: Vec<(&str, Kind)> = library.autosaves.iter().map(|m| (m.name.as_str(), m.kind)).collect();
    assert_eq!(
        autosaves,
        [("2026-12-15 10:47:31", Kind::BlocksAutosave), ("2026-12-15 10:42:07", Kind::BlocksAutosave)]
    );
}

#[test]
fn a_blocks_file_outside_a_save_folder_is_named_by_its_folder_too() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("Rocket")).unwrap();
    std::fs::copy(class().join("Seesaw/model.obj"), dir.path().join("Rocket/model.obj")).unwrap();
    std::fs::copy(class().join("thin-wall.stl"), dir.path().join("Rocket/thin-wall.stl")).unwrap();
    let mut names: Vec<String> = find_models(&[dir.path().to_path_buf()]).models.into_iter().map(|m| m.name).collect();
    names.sort();
    assert_eq!(names, ["Rocket (model.obj)", "thin-wall.stl"], "no materials or Blocks file: not a save");
}

#[test]
fn a_rendered_thumbnail_and_kept_verdicts_count_while_the_model_is_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    copy_class(&class(), dir.path(), &[]);
    let stl = dir.path().join("thin-wall.stl");
    let entry = |dir: &Path| find_models(&[dir.to_path_buf()]).models.into_iter().find(|m| m.file == stl).unwrap();
    assert_eq!((entry(dir.path()).thumbnail, entry(dir.path()).verdicts), (None, None));
    let picture = rendered_thumbnail(&stl);
    assert_eq!(picture, dir.path().join(".printready/thumbnails/thin-wall.stl.png"));
    std::fs::create_dir_all(picture.parent().unwrap()).unwrap();
    std::fs::write(&picture, b"a picture").unwrap();
    let verdicts = Verdicts { one_piece: true, stands: true, strong: false };
    remember_verdicts(&stl, verdicts).unwrap();
    assert_eq!((entry(dir.path()).thumbnail, entry(dir.path()).verdicts), (Some(picture.clone()), Some(verdicts)));
    // Saved again after both: neither is of it any more.
    File::options().write(true).open(&stl).unwrap().set_modified(SystemTime::now() + Duration::from_secs(5)).unwrap();
    assert_eq!((entry(dir.path()).thumbnail, entry(dir.path()).verdicts), (None, None));
}

/// Two models with the same surface, triangulated perhaps another way: as many triangles over
/// the same vertices, the same area and volume.
fn assert_same_surface(a: &Model, b: &Model, name: &str) {
    assert_eq!(a.solid_triangles().len(), b.solid_triangles().len(), "{name}: triangles");
    let corners = |m: &Model| {
        let mut p: Vec<[u64; 3]> = m.positions.iter().map(|p| p.to_array().map(f64::to_bits)).collect();
        p.sort_unstable();
        p
    };
    assert_eq!(corners(a), corners(b), "{name}: vertices");
    let area = |m: &Model| {
        let at = |v: u32| m.positions[v as usize];
        m.solid_triangles().iter().map(|&[p, q, r]| (at(q) - at(p)).cross(at(r) - at(p)).length() / 2.0).sum::<f64>()
    };
    assert!((area(a) - area(b)).abs() <= 1e-9 * area(a), "{name}: area");
    assert!((a.signed_volume() - b.signed_volume()).abs() <= 1e-9 * a.signed_volume().abs(), "{name}: volume");
}

#[test]
fn a_saves_polygon_obj_triangulated_obj_and_gltf_are_the_same_model() {
    let verdicts = |model: &Path| {
        let loaded = load_path(model, &ImportOptions::default()).unwrap();
        let report = ModelReport::new("", &Ok(loaded.clone()), &PrintProfile::default());
        let verdicts = [report.connectedness.unwrap().approved, report.balance.unwrap().approved];
        (loaded.model, verdicts, report.strength.unwrap().approved)
    };
    for save in ["Seesaw", "Leaning tower", "Floating roof"] {
        let folder = class().join(save);
        let (polygons, polygon_verdicts, polygon_strong) = verdicts(&folder.join("model.obj"));
        let (triangles, triangle_verdicts, triangle_strong) = verdicts(&folder.join("model-triangulated.obj"));
        assert_same_surface(&polygons, &triangles, save);
        assert_eq!((polygon_verdicts, polygon_strong), (triangle_verdicts, triangle_strong), "{save}");
        if folder.join("model.gltf").exists() {
            let (gltf, gltf_verdicts, gltf_strong) = verdicts(&folder.join("model.gltf"));
            let (lo, hi) = triangles.bounds();
            let precision = lo.abs().max(hi.abs()).max_element() * 4.0 * f64::from(f32::EPSILON);
            assert_same_triangles(&polygons, &gltf, precision);
            assert_eq!((gltf_verdicts, gltf_strong), (triangle_verdicts, triangle_strong), "{save}");
        }
    }
}
