//! Loading the largest corpus models (`../shared/corpus`; skipped when absent): reading, welding
//! and clean-up together, and welding and clean-up alone.

use criterion::{Criterion, criterion_group, criterion_main};
use printready_core::Model;
use printready_core::io::import::{ImportOptions, load_path, read_raw_path};
use std::path::PathBuf;
use std::time::Duration;

const LARGEST: &[&str] = &[
    "mikedh__trimesh/models/counter.unitsmm.STL",
    "alecjacobson__common-3d-test-models/data/ogre.obj",
    "blocks/Akhlei__test_type/model-triangulated.obj",
    "alecjacobson__common-3d-test-models/data/horse.ply",
];

fn corpus() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("corpus absent at {}: corpus benchmarks skipped", dir.display());
        None
    }
}

fn load_corpus(c: &mut Criterion) {
    let Some(dir) = corpus() else { return };
    let mut group = c.benchmark_group("load");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    for name in LARGEST {
        let path = dir.join(name);
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let label =
            format!("{} ({} triangles)", path.file_name().unwrap().to_string_lossy(), model.cleanup.triangles_read);
        group.bench_function(format!("read+weld {label}"), |b| {
            b.iter(|| load_path(&path, &ImportOptions::default()).unwrap())
        });
        let (raw, format, _) = read_raw_path(&path).unwrap();
        group.bench_function(format!("weld+clean {label}"), |b| {
            b.iter(|| Model::from_raw(raw.clone(), format.default_up()).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, load_corpus);
criterion_main!(benches);
