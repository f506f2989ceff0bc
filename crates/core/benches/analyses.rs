//! The analyses on the Blocks corpus models, the Stanford bunny, the ogre, and generated scenes of
//! overlapping primitives (1,000,000 triangles for connectedness and balance, 100,000 for
//! strength). What needs no solid (connectedness as modelled, the balance's first look) and the
//! whole analysis (solid included) are measured apart; strength by its three parts, and whole
//! given the solid the analyses share (its print density, which balance computes too, is kept in
//! the solid after the first run). The solid export's union on two Blocks models.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use printready_core::PrintProfile;
use printready_core::analysis::balance;
use printready_core::analysis::connectedness::{self, as_modelled};
use printready_core::analysis::{strength, thesis_weakness};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::mesh::axes::UpAxis;
use printready_core::mesh::model::{Model, RawMesh};
use printready_core::volume::sections::{Side, Slicer};
use printready_core::volume::solid::Solid;
use printready_core::volume::thickness;
use printready_core::volume::union::union_of_shells;
use std::path::PathBuf;
use std::time::Duration;

const MODELS: &[&str] = &[
    "blocks/icosa-foundation__open-blocks/Assets/Resources/Tutorial/TutorialBillboard/sign.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Resources/Tutorial/TutorialBillboard/model.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-robopup/poly-robopup.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-horse/poly-horse.obj",
    "blocks/Akhlei__test_type/model-triangulated.obj",
    "alecjacobson__common-3d-test-models/data/stanford-bunny.obj",
    "alecjacobson__common-3d-test-models/data/ogre.obj",
];

/// Closed prisms of 26 sides (100 triangles each) scattered in a 100 mm cube so that many overlap.
fn scene(prisms: usize) -> Model {
    let mut raw = RawMesh::default();
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut random = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let sides = 26;
    for _ in 0..prisms {
        let centre = DVec3::new(random(), random(), random()) * 100.0;
        let (radius, height) = (1.0 + 2.0 * random(), 2.0 + 6.0 * random());
        let base = raw.positions.len() as u32;
        for level in [0.0, height] {
            for k in 0..sides {
                let a = std::f64::consts::TAU * k as f64 / sides as f64;
                raw.positions.push(centre + DVec3::new(radius * a.cos(), level, radius * a.sin()));
            }
        }
        let top = base + sides;
        for k in 0..sides {
            let n = (k + 1) % sides;
            raw.triangles.push([base + k, top + k, top + n]);
            raw.triangles.push([base + k, top + n, base + n]);
        }
        for k in 1..sides - 1 {
            raw.triangles.push([base, base + k, base + k + 1]);
            raw.triangles.push([top, top + k + 1, top + k]);
        }
    }
    Model::from_raw(raw, UpAxis::Y).unwrap()
}

fn models() -> Vec<(String, Model)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    let mut models: Vec<(String, Model)> = Vec::new();
    if dir.is_dir() {
        for name in MODELS {
            let model = load_path(&dir.join(name), &ImportOptions::default()).unwrap().model;
            models.push((name.rsplit('/').next().unwrap().to_owned(), model));
        }
    } else {
        eprintln!("corpus absent at {}: corpus benchmarks skipped", dir.display());
    }
    models.push(("scene of 10000 prisms".to_owned(), scene(10_000)));
    models
}

const STRENGTH_MODELS: &[&str] = &["sign.obj", "stanford-bunny.obj"];

/// Blocks models whose unions need the repairs: T-junctions and holes (robopup), a hairline gap
/// (sign) and sealed hollows (both).
const SOLID_MODELS: &[&str] = &["sign.obj", "poly-robopup.obj"];

/// The sections of the strength analysis's first pass, every `section_spacing_mm` at print
/// scale along each axis, with their regions: the planes `benches/peer/trimesh_peer.py` gives
/// trimesh's `section_multiplane`.
fn default_sections(model: &Model, profile: &PrintProfile) -> usize {
    let triangles = model.solid_triangles();
    let slicer = Slicer::new(&model.positions, &triangles);
    let (lo, hi) = model.bounds();
    let step = profile.section_spacing_mm / model.print_scale(profile.target_size_mm);
    (0..3)
        .map(|axis| {
            let count = ((hi[axis] - lo[axis]) / step - 0.5).ceil().max(0.0) as usize;
            let offsets: Vec<f64> = (0..count).map(|i| lo[axis] + (i as f64 + 0.5) * step).collect();
            slicer.sections(axis, &offsets, Side::Above).iter().map(|s| s.regions.len()).sum::<usize>()
        })
        .sum()
}

fn bench(c: &mut Criterion) {
    let profile = PrintProfile::default();
    let models = models();
    let mut group = c.benchmark_group("connectedness");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, model) in &models {
        let label = format!("{name} ({} triangles)", model.triangles.len());
        group.bench_function(format!("as modelled {label}"), |b| b.iter(|| as_modelled(model)));
        group.bench_function(format!("whole {label}"), |b| {
            b.iter(|| connectedness::analyse(model, &Solid::build(model, &profile), &profile))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("balance");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, model) in &models {
        let label = format!("{name} ({} triangles)", model.triangles.len());
        group.bench_function(format!("first look {label}"), |b| b.iter(|| balance::first_look(model, &profile)));
        group.bench_function(format!("whole {label}"), |b| {
            b.iter(|| balance::analyse(model, &Solid::build(model, &profile), &profile))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("strength");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    let scene = ("scene of 1000 prisms".to_owned(), scene(1_000));
    for (name, model) in models.iter().filter(|(n, _)| STRENGTH_MODELS.contains(&n.as_str())).chain([&scene]) {
        let label = format!("{name} ({} triangles)", model.triangles.len());
        let solid = Solid::build(model, &profile);
        group.bench_function(format!("thesis baseline {label}"), |b| b.iter(|| thesis_weakness::analyse(model)));
        group.bench_function(format!("thickness {label}"), |b| b.iter(|| thickness::measure(model, &profile)));
        group.bench_function(format!("sections {label}"), |b| b.iter(|| default_sections(model, &profile)));
        group.bench_function(format!("section loads {label}"), |b| {
            b.iter(|| strength::section_loads(model, &solid, &profile))
        });
        group.bench_function(format!("whole given the solid {label}"), |b| {
            b.iter(|| strength::analyse(model, &solid, &profile))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("solid export");
    group.sample_size(10).measurement_time(Duration::from_secs(20));
    for (label, model) in models.iter().filter(|(label, _)| SOLID_MODELS.contains(&label.as_str())) {
        group.bench_function(format!("union of shells {label}"), |b| b.iter(|| union_of_shells(model, &profile)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
