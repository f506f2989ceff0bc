"""Issue 22's scaling table: the whole `printready check --timings` on the generated scene of the
core's benchmarks (closed 26-sided prisms of 100 triangles, scattered in a 100 mm cube so that many
overlap, the same generator and seed as crates/core/benches/analyses.rs) at 10,000, 100,000 and
1,000,000 triangles: each check's time and peak memory as the check reports them, the median of
--runs, and how each grows from one size to the next.

    python3 benches/peer/scaling.py [--printready PATH] [--runs 3]
"""

import arguments
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

SIZES = [10_000, 100_000, 1_000_000]
MASK = (1 << 64) - 1


def scene_obj(prisms):
    """The benchmarks' scene of `prisms` prisms as OBJ text."""
    seed = 0x9E3779B97F4A7C15

    def random():
        nonlocal seed
        seed ^= (seed << 13) & MASK
        seed ^= seed >> 7
        seed ^= (seed << 17) & MASK
        return (seed >> 11) / float(1 << 53)

    sides = 26
    lines = []
    faces = []
    base = 1
    for _ in range(prisms):
        centre = [random() * 100.0, random() * 100.0, random() * 100.0]
        radius, height = 1.0 + 2.0 * random(), 2.0 + 6.0 * random()
        for level in (0.0, height):
            for k in range(sides):
                a = math.tau * k / sides
                lines.append(f"v {centre[0] + radius * math.cos(a)} {centre[1] + level} {centre[2] + radius * math.sin(a)}")
        top = base + sides
        for k in range(sides):
            n = (k + 1) % sides
            faces.append(f"f {base + k} {top + k} {top + n}")
            faces.append(f"f {base + k} {top + n} {base + n}")
        for k in range(1, sides - 1):
            faces.append(f"f {base} {base + k} {base + k + 1}")
            faces.append(f"f {top} {top + k + 1} {top + k}")
        base += 2 * sides
    return "\n".join(lines + faces) + "\n"


def check(printready, path):
    """The check's own time (s) and peak memory (MB) from its --timings table."""
    run = subprocess.run([printready, "check", "--timings", "--json", path], capture_output=True, text=True)
    found = re.search(r"([0-9.]+) s in all, peak memory ([0-9]+) MB", run.stderr)
    if not found:
        sys.exit(f"no timings from {path}: {run.stderr[-400:]}")
    return float(found.group(1)), float(found.group(2))


def main():
    parser = arguments.parser(__doc__)
    args = arguments.parse(parser)
    print("| triangles | check | peak memory | time grows | memory grows |")
    print("|---|---|---|---|---|")
    previous = None
    with tempfile.TemporaryDirectory() as folder:
        for triangles in SIZES:
            path = os.path.join(folder, f"scene-{triangles}.obj")
            with open(path, "w") as f:
                f.write(scene_obj(triangles // 100))
            runs = [check(args.printready, path) for _ in range(args.runs)]
            seconds = statistics.median(r[0] for r in runs)
            memory = statistics.median(r[1] for r in runs)
            growth = ("", "") if previous is None else (f"{seconds / previous[0]:.1f}x", f"{memory / previous[1]:.1f}x")
            print(f"| {triangles:,} | {seconds:.2f} s | {memory:.0f} MB | {growth[0]} | {growth[1]} |")
            previous = (seconds, memory)


if __name__ == "__main__":
    main()
