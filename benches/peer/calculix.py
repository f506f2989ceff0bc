"""Issue 23's peer check: printready's finite-element solve against CalculiX (`ccx`, Debian's
calculix-ccx) on the same voxel mesh of the playground shapes in assets/shapes/. The core's
example `calculix_deck` meshes a shape, solves it and writes the CalculiX deck of the same mesh
(C3D8I elements, PLA, each element's as-printed weight times the drop factor, the base held);
ccx solves the deck; this script reads ccx's Gauss-point stresses, extrapolates them to each
element's corners (trilinearly, as ccx does for its nodal output), applies the safety rule
independently (numpy's eigenvectors; each principal stress against the strength between layers
where its direction is nearer the vertical, along them otherwise) over the elements printready
quotes (their corners 1.5 mm from singular edges), and compares the weakest quoted safety
factor (within 5 %) and its place (within 2 mm). It also has ccx find the first buckling factors
of the same load (`*BUCKLE`, six modes: asked for one, its Lanczos iteration can miss the lowest)
and compares the lowest with printready's (within 5 % where it is under 100, where buckling can
decide a verdict; printed above). Exits 1 when a shape is outside any of these.

    cargo build -p printready-core --example calculix_deck
    python3 benches/peer/calculix.py [--shapes cantilever,bridge,...] [--element-mm 1]
    python3 benches/peer/calculix.py --convergence     # printready alone, three element sizes
    python3 benches/peer/calculix.py --convergence --buckling --shapes plate,cantilever   # and CalculiX
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHAPES_DIR = os.path.join(HERE, "..", "..", "assets", "shapes")
SHAPES = ["cantilever", "t", "l", "bridge", "frame", "plate", "tower", "post", "table"]
SAFETY_TOLERANCE = 0.05
BUCKLING_TOLERANCE = 0.05
# Above this many times the drop load, buckling cannot decide a verdict (the section or solve's
# weakest place is weaker). There the plate's first mode is local to the re-entrant corners under
# it, where the stress is singular: its factor falls without end as the mesh is refined, in both
# solvers, and on a mode that changes within an element the two elements differ (printready 1162,
# CalculiX 900 at 1 mm; `--convergence --buckling`). Every other shape's agrees within 0.1 %.
BUCKLING_JUDGED_BELOW = 100.0
PLACE_TOLERANCE_MM = 2.0
# CalculiX numbers the Gauss points with x fastest, then y, then z; printready in its corners'
# order, whose third and fourth (and seventh and eighth) are swapped against that.
CCX_POINT_OF_OURS = [0, 1, 3, 2, 4, 5, 7, 6]
CORNERS = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]])
# Row c: the weights of the eight Gauss points (at ±1/√3, in the corners' order) in the trilinear
# field through them, at corner c.
TO_CORNERS = np.prod(1 + np.sqrt(3) * CORNERS[:, None, :] * CORNERS[None, :, :], axis=2) / 8


def deck_binary():
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(HERE, "..", "..", "target"))
    return os.path.join(target, "debug", "examples", "calculix_deck")


def solve_ours(binary, shape, folder, element_mm):
    model = os.path.join(SHAPES_DIR, shape + ".obj")
    run = subprocess.run([binary, model, folder, str(element_mm)], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"{shape}: calculix_deck failed: {run.stderr.strip()}")
    with open(os.path.join(folder, "printready.json")) as f:
        return json.load(f)


def ccx_stresses(folder):
    """Each element's eight Gauss-point stresses from ccx's .dat, as xx, yy, zz, xy, yz, zx."""
    subprocess.run(["ccx", "-i", "mesh"], cwd=folder, capture_output=True, check=True)
    with open(os.path.join(folder, "mesh.dat")) as f:
        lines = f.read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip().startswith("stresses"))
    stresses = {}
    for line in lines[start + 2 :]:
        parts = line.split()
        if len(parts) != 8:
            break
        sxx, syy, szz, sxy, sxz, syz = map(float, parts[2:])
        stresses.setdefault(int(parts[0]) - 1, []).append([sxx, syy, szz, sxy, syz, sxz])
    return stresses


def ccx_buckling(folder):
    """The lowest positive buckling factor ccx finds for the buckling deck."""
    subprocess.run(["ccx", "-i", "buckle"], cwd=folder, capture_output=True, check=True)
    with open(os.path.join(folder, "buckle.dat")) as f:
        lines = f.read().splitlines()
    start = next(i for i, line in enumerate(lines) if "B U C K L I N G" in line)
    factors = []
    for line in lines[start + 1 :]:
        parts = line.split()
        if len(parts) == 2 and parts[0].isdigit():
            factors.append(float(parts[1]))
        elif factors:
            break
    positive = [f for f in factors if f > 0]
    return min(positive) if positive else None


def safety(stress, in_plane, between_layers):
    xx, yy, zz, xy, yz, zx = stress
    values, vectors = np.linalg.eigh(np.array([[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]))
    factors = []
    for value, direction in zip(values, vectors.T):
        strength = between_layers if abs(direction[1]) > 2**-0.5 else in_plane
        factors.append(strength / abs(value) if value != 0 else float("inf"))
    return min(factors)


def compare(binary, shape, element_mm):
    with tempfile.TemporaryDirectory() as folder:
        ours = solve_ours(binary, shape, folder, element_mm)
        theirs = ccx_stresses(folder)
        their_buckling = ccx_buckling(folder)
    elements = ours["elements"]
    worst_stress_gap = 0.0
    factors = {}
    for e, element in enumerate(elements):
        points = [theirs[e][CCX_POINT_OF_OURS[p]] for p in range(8)]
        scale = max(max(abs(s) for s in point) for point in element["stresses_mpa"]) or 1.0
        gap = max(abs(a - b) for ours_point, point in zip(element["stresses_mpa"], points) for a, b in zip(ours_point, point))
        worst_stress_gap = max(worst_stress_gap, gap / scale)
        if element["quoted"]:
            strengths = ours["strength_in_plane_mpa"], ours["strength_between_layers_mpa"]
            factors[e] = min(safety(corner, *strengths) for corner in TO_CORNERS @ np.array(points))
    weakest = min(factors.values())
    # A symmetric shape has its weakest place more than once: the nearest of them.
    places = [elements[e]["centre_mm"] for e, f in factors.items() if f <= weakest * (1 + 1e-6)]
    ours_factor, ours_place = ours["min_safety_factor"], np.array(ours["weakest_mm"])
    apart = min(float(np.linalg.norm(ours_place - np.array(p))) for p in places)
    gap = abs(ours_factor - weakest) / weakest
    our_buckling = ours["buckling_load_factor"]
    if our_buckling is None or their_buckling is None:
        buckling_gap = 0.0 if our_buckling == their_buckling else float("inf")
    else:
        buckling_gap = abs(our_buckling - their_buckling) / their_buckling
    buckling_judged = their_buckling is not None and their_buckling < BUCKLING_JUDGED_BELOW
    return {
        "shape": shape,
        "elements": len(elements),
        "iterations": ours["iterations"],
        "ours": ours_factor,
        "ccx": weakest,
        "gap": gap,
        "apart_mm": apart,
        "stress_gap": worst_stress_gap,
        "buckling": (our_buckling, their_buckling, buckling_gap, buckling_judged),
        "ok": gap <= SAFETY_TOLERANCE
        and apart <= PLACE_TOLERANCE_MM
        and (not buckling_judged or buckling_gap <= BUCKLING_TOLERANCE),
    }


def convergence(binary, shapes, sizes, buckling):
    """The weakest quoted safety factor at each element size; with `buckling`, the buckling factor
    instead, printready's and CalculiX's (ccx takes minutes on the finest mesh)."""
    print("| shape | " + " | ".join(f"{s} mm" for s in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    for shape in shapes:
        figures = []
        for size in sizes:
            with tempfile.TemporaryDirectory() as folder:
                ours = solve_ours(binary, shape, folder, size)
                elements = f"{len(ours['elements']):,} el."
                if buckling:
                    theirs = ccx_buckling(folder)
                    figures.append(f"{figure(ours['buckling_load_factor'])}, CalculiX {figure(theirs)} ({elements})")
                else:
                    figures.append(f"{ours['min_safety_factor']:.2f} ({elements})")
        print(f"| {shape} | " + " | ".join(figures) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deck", default=deck_binary(), help="the calculix_deck example binary")
    parser.add_argument("--shapes", default=",".join(SHAPES))
    parser.add_argument("--element-mm", type=float, default=1.0)
    parser.add_argument("--convergence", action="store_true")
    parser.add_argument("--buckling", action="store_true", help="with --convergence: the buckling factors")
    args = parser.parse_args()
    if not os.path.isfile(args.deck):
        sys.exit(f"{args.deck}: not built (cargo build -p printready-core --example calculix_deck)")
    shapes = args.shapes.split(",")
    if args.convergence:
        convergence(args.deck, shapes, [2.0, 1.0, 0.5], args.buckling)
        return
    print(
        "| shape | elements | CG iterations | printready | CalculiX | gap | weakest apart | largest stress gap "
        "| buckling: printready | CalculiX | gap |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failed = []
    for shape in shapes:
        r = compare(args.deck, shape, args.element_mm)
        ours_b, theirs_b, b_gap, judged = r["buckling"]
        print(
            f"| {r['shape']} | {r['elements']:,} | {r['iterations']} | {r['ours']:.3f} | {r['ccx']:.3f} | "
            f"{100 * r['gap']:.1e} % | {r['apart_mm']:.2f} mm | {100 * r['stress_gap']:.1e} % | "
            f"{figure(ours_b)} | {figure(theirs_b)} | {100 * b_gap:.2f} %{'' if judged else ' (not judged)'} |"
        )
        if not r["ok"]:
            failed.append(shape)
    if failed:
        sys.exit(f"outside {100 * SAFETY_TOLERANCE:.0f} % or {PLACE_TOLERANCE_MM} mm: {', '.join(failed)}")


def figure(x):
    return "none" if x is None else f"{x:.4g}"


if __name__ == "__main__":
    main()
