"""Times trimesh on the models of benches/analyses.rs, to compare with printready on the same
machine: connectedness (body_count, split), balance (center_mass plus convex_hull) and sections
(section_multiplane on the strength analysis's default planes: every 2 mm at a print size of
100 mm, along each axis, as the "sections" benchmark cuts them).
`python3 trimesh_peer.py CORPUS_DIR` prints the median of 10 runs per model, loading excluded."""
import statistics
import sys
import time

import numpy as np
import trimesh

SPACING_MM = 2.0
TARGET_MM = 100.0

MODELS = [
    "blocks/icosa-foundation__open-blocks/Assets/Resources/Tutorial/TutorialBillboard/sign.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Resources/Tutorial/TutorialBillboard/model.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-robopup/poly-robopup.obj",
    "blocks/icosa-foundation__open-blocks/Assets/Mogwai/Design/Models/poly-horse/poly-horse.obj",
    "blocks/Akhlei__test_type/model-triangulated.obj",
    "alecjacobson__common-3d-test-models/data/stanford-bunny.obj",
    "alecjacobson__common-3d-test-models/data/ogre.obj",
]


def median_ms(mesh, run, repeat=10):
    """Median time of run(fresh) on a fresh copy each time: trimesh caches its results."""
    times = []
    for _ in range(repeat):
        fresh = trimesh.Trimesh(mesh.vertices.copy(), mesh.faces.copy(), process=False)
        start = time.perf_counter()
        run(fresh)
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


def multiplane_sections(mesh):
    """Sections with their polygons (trimesh's planar paths with holes) along x, y and z."""
    lo, hi = mesh.bounds
    step = SPACING_MM / (TARGET_MM / (hi - lo).max())
    for axis in range(3):
        normal = np.eye(3)[axis]
        heights = np.arange(step / 2, hi[axis] - lo[axis], step)
        for path in mesh.section_multiplane(plane_origin=lo, plane_normal=normal, heights=heights):
            if path is not None:
                path.polygons_full


for name in MODELS:
    mesh = trimesh.load(f"{sys.argv[1]}/{name}", force="mesh", process=True)

    body_count = median_ms(mesh, lambda m: m.body_count)
    split = median_ms(mesh, lambda m: m.split(only_watertight=False))
    balance = median_ms(mesh, lambda m: (m.center_mass, m.convex_hull))
    sections = median_ms(mesh, multiplane_sections)
    print(f"{name.rsplit('/', 1)[-1]} ({len(mesh.faces)} triangles): body_count {body_count:.2f} ms, "
          f"split {split:.2f} ms, center_mass + convex_hull {balance:.2f} ms, sections {sections:.2f} ms")
