//! Import and export: round trips, real tools reading what we write, and bad input.

mod common;

use common::assert_same_triangles;
use glam::DVec3;

use printready_core::io::export::{ExportFormat, export};
use printready_core::io::import::{Format, ImportOptions, Problem, load_bytes, load_path, read_file_in_chunks};
use std::path::{Path, PathBuf};
use std::process::Command;

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
}

/// An outside tool, or `None` with a one-line message when it is missing (a failure under CI,
/// where `.ci/run` installs it).
fn tool(name: &str) -> Option<PathBuf> {
    let found = std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .map(|dir| dir.join(name))
        .find(|p| p.is_file());
    if found.is_none() {
        assert!(std::env::var("CI").is_err(), "{name} is missing under CI");
        eprintln!("{name} not installed: test skipped");
    }
    found
}

#[test]
fn round_trips_keep_the_triangles() {
    let original = load_path(&asset("models/seesaw.obj"), &ImportOptions::default()).unwrap().model;
    let dir = tempfile::tempdir().unwrap();
    // Exported at the model's own size, so positions compare directly.
    let size = original.opened_extent;
    for (name, format) in [
        ("out.stl", ExportFormat::StlBinary),
        ("ascii.stl", ExportFormat::StlAscii),
        ("out.3mf", ExportFormat::ThreeMf),
        ("out.obj", ExportFormat::Obj),
    ] {
        let path = dir.path().join(name);
        let done = export(&original, &path, format, size).unwrap();
        assert_eq!(done.triangles, 24);
        let back = load_path(&path, &ImportOptions::default()).unwrap();
        assert!(back.warnings.is_empty(), "{name}: {:?}", back.warnings);
        assert_same_triangles(&original, &back.model, 1e-4);
        assert_eq!(back.model.cleanup.flipped_shells, 0, "{name}: winding kept outward");
        if format == ExportFormat::Obj {
            assert_eq!(back.model.parts, original.parts);
            assert_eq!(back.model.materials, original.materials);
        }
    }
}

#[test]
fn export_scales_to_the_target_and_turns_z_up() {
    let model = load_path(&asset("models/seesaw.obj"), &ImportOptions::default()).unwrap().model;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.stl");
    let done = export(&model, &path, ExportFormat::StlBinary, 200.0).unwrap();
    // The seesaw is 100 x 34 x 24 with Y up: at 200 mm and Z up it is 200 x 48 x 68.
    let size = done.size_mm;
    assert!((size - DVec3::new(200.0, 48.0, 68.0)).abs().max_element() < 1e-4, "{size}");
}

#[test]
fn prusaslicer_reads_our_3mf() {
    let Some(prusa) = tool("prusa-slicer") else { return };
    let model = load_path(&asset("models/seesaw.obj"), &ImportOptions::default()).unwrap().model;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seesaw.3mf");
    export(&model, &path, ExportFormat::ThreeMf, 100.0).unwrap();
    let out = Command::new(prusa).arg("--info").arg(&path).output().unwrap();
    let info = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{info}{}", String::from_utf8_lossy(&out.stderr));
    // The two boxes overlap nowhere: 100 x 4 x 12 on 12 x 30 x 24.
    let volume = 100.0 * 4.0 * 12.0 + 12.0 * 30.0 * 24.0;
    assert!(info.contains("number_of_facets = 24"), "{info}");
    let reported: f64 = info
        .lines()
        .find_map(|l| l.trim().strip_prefix("volume = "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no volume in {info}"));
    assert!((reported - volume).abs() < 0.5, "{reported} != {volume}");
}

#[test]
fn exported_closed_corpus_model_needs_no_repair() {
    let corpus =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus/mikedh__trimesh/models/featuretype.STL");
    if !corpus.is_file() {
        assert!(std::env::var("CI").is_err(), "corpus missing under CI");
        eprintln!("corpus absent: test skipped");
        return;
    }
    let (Some(admesh), Some(prusa)) = (tool("admesh"), tool("prusa-slicer")) else { return };
    let model = load_path(&corpus, &ImportOptions::default()).unwrap().model;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("featuretype.stl");
    export(&model, &path, ExportFormat::StlBinary, 100.0).unwrap();

    let out = Command::new(admesh).arg(&path).output().unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{report}");
    for line in
        ["Edges fixed", "Backwards edges", "Normals fixed", "Facets removed", "Facets added", "Degenerate facets"]
    {
        let value = report
            .lines()
            .find(|l| l.trim_start().starts_with(line))
            .and_then(|l| l.split(':').nth(1))
            .map(|v| v.trim().to_owned())
            .unwrap_or_else(|| panic!("admesh did not report '{line}':\n{report}"));
        assert_eq!(value, "0", "admesh: {line} = {value}\n{report}");
    }

    let out = Command::new(prusa).arg("--info").arg(&path).output().unwrap();
    let info = String::from_utf8_lossy(&out.stdout);
    assert!(info.contains("manifold = yes"), "{info}");
}

fn load_error(bytes: &[u8], name: &str) -> String {
    match load_bytes(bytes, name, &ImportOptions::default()) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    assert_eq!(load_error(b"", "empty.obj"), "the file is empty");
    assert_eq!(load_error(b"", "empty.stl"), "the file is empty");
    // Random bytes are refused as what they are not, each format by its own reader.
    let random: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
    let refusal = |name: &str| load_bytes(&random, name, &ImportOptions::default()).err().map(|e| e.problem);
    assert!(matches!(refusal("random.stl"), Some(Problem::Truncated { needed, bytes: 4096, .. }) if needed > 4096));
    assert!(matches!(refusal("random.obj"), Some(Problem::NotText(Format::Obj))));
    assert!(matches!(refusal("random.ply"), Some(Problem::Unreadable { format: Format::Ply, .. })));
    assert!(matches!(refusal("random.3mf"), Some(Problem::Unreadable { format: Format::ThreeMf, .. })));
    let mut truncated = vec![0u8; 80];
    truncated.extend(10u32.to_le_bytes());
    truncated.extend([0u8; 50 * 3]);
    assert!(load_error(&truncated, "t.stl").contains("truncated binary STL"));
    let mut lying = vec![0u8; 80];
    lying.extend(u32::MAX.to_le_bytes());
    lying.extend([0u8; 50]);
    assert!(load_error(&lying, "lie.stl").contains("4294967295 triangles"));

    let nan = load_error(b"v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj");
    assert!(nan.starts_with("line 2:") && nan.contains("finite"), "{nan}");
    let inf = load_error(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex inf 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n", "inf.stl");
    assert!(inf.starts_with("line 5:") && inf.contains("finite"), "{inf}");
    let mut binary_nan = vec![0u8; 80];
    binary_nan.extend(1u32.to_le_bytes());
    let mut record = [0u8; 50];
    record[12..16].copy_from_slice(&f32::NAN.to_le_bytes());
    binary_nan.extend(record);
    assert!(load_error(&binary_nan, "nan.stl").contains("not a finite number"));

    let out_of_range = load_error(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "range.obj");
    assert!(out_of_range.starts_with("line 4:") && out_of_range.contains("vertex 7"), "{out_of_range}");
    let text_only = load_error(b"# just a comment\n", "comment.obj");
    assert!(text_only.contains("no triangles"), "{text_only}");
}

#[test]
fn a_two_gigabyte_file_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.stl");
    std::fs::File::create(&path).unwrap().set_len(2_000_000_000).unwrap(); // sparse: no disk used
    let message = load_path(&path, &ImportOptions::default()).unwrap_err().to_string();
    assert!(message.contains("2.0 GB"), "{message}");
}

#[test]
fn a_million_vertex_obj_loads() {
    // A 500 x 500 grid of quads with its own corners, as Blocks writes: a million vertices.
    let mut text = String::with_capacity(40_000_000);
    let n = 500;
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f64, j as f64);
            text += &format!("v {x} 0 {z}\nv {} 0 {z}\nv {} 0 {}\nv {x} 0 {}\n", x + 1.0, x + 1.0, z + 1.0, z + 1.0);
        }
    }
    for q in 0..n * n {
        let b = 4 * q + 1;
        text += &format!("f {} {} {} {}\n", b, b + 3, b + 2, b + 1);
    }
    let loaded = load_bytes(text.as_bytes(), "grid.obj", &ImportOptions::default()).unwrap();
    assert_eq!(loaded.model.cleanup.triangles_read, 2 * n * n);
    assert_eq!(loaded.model.positions.len(), (n + 1) * (n + 1), "shared corners weld");
}

#[test]
fn missing_mtl_and_comma_decimals() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dutch.obj");
    std::fs::write(&path, "mtllib gone.mtl\nusemtl rood\nv 0,5 0 0\nv 1,5 0 0\nv 0,5 1,25 0\nv 0,5 0 -0,5\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n").unwrap();
    let loaded = load_path(&path, &ImportOptions::default()).unwrap();
    assert_eq!(loaded.model.triangles.len(), 4);
    assert!(loaded.model.topology().closed);
    let (lo, hi) = loaded.model.file_bounds();
    assert_eq!((lo.x, hi.x, hi.y, lo.z), (0.5, 1.5, 1.25, -0.5));
    assert!(loaded.warnings.iter().any(|w| w.to_string().contains("gone.mtl")), "{:?}", loaded.warnings);
    assert!(loaded.warnings.iter().any(|w| w.to_string().contains("comma")), "{:?}", loaded.warnings);
}

#[test]
fn a_file_is_read_in_chunks_with_its_progress_and_stops_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.stl");
    std::fs::write(&path, vec![7u8; 3 << 20]).unwrap();
    let mut seen = Vec::new();
    let bytes = read_file_in_chunks(&path, |read, of| {
        seen.push((read, of));
        true
    })
    .unwrap()
    .expect("read to the end");
    assert_eq!(bytes.len(), 3 << 20);
    assert_eq!(seen, [(1 << 20, 3 << 20), (2 << 20, 3 << 20), (3 << 20, 3 << 20)]);
    let mut calls = 0;
    let stopped = read_file_in_chunks(&path, |_, _| {
        calls += 1;
        false
    });
    assert_eq!((stopped.unwrap(), calls), (None, 1));
}
