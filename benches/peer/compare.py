"""Issue 22's comparison: `printready check --json` (every analysis) against trimesh_check.py (load,
bodies, centre of mass, convex hull, 100 sections) on three corpus files, each a whole process,
the median of three runs, the same files in one run. Prints the table, with how many times
trimesh's time ours is.

    python3 benches/peer/compare.py [--printready PATH] [--corpus ../shared/corpus] [--runs 3]
"""

import arguments
import json
import os
import statistics
import subprocess
import sys
import time

FILES = [
    ("sign.obj (Blocks)", "blocks/icosa-foundation__open-blocks/Assets/Resources/Tutorial/TutorialBillboard/sign.obj"),
    ("stanford-bunny.obj", "alecjacobson__common-3d-test-models/data/stanford-bunny.obj"),
    ("ogre.obj", "alecjacobson__common-3d-test-models/data/ogre.obj"),
]
HERE = os.path.dirname(os.path.abspath(__file__))


def seconds(command, runs):
    """The median wall time of `command` over `runs` runs, in seconds."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def triangles(printready, path):
    report = subprocess.run([printready, "check", "--json", path], capture_output=True, text=True, check=False)
    return json.loads(report.stdout)["models"][0]["model"]["triangles"]


def main():
    parser = arguments.parser(__doc__)
    parser.add_argument("--corpus", default=os.path.join(HERE, "..", "..", "..", "shared", "corpus"))
    args = arguments.parse(parser)
    print("| file | triangles | printready | trimesh | trimesh time / ours |")
    print("|---|---|---|---|---|")
    for name, relative in FILES:
        path = os.path.join(args.corpus, relative)
        if not os.path.isfile(path):
            sys.exit(f"{path}: the corpus is not there")
        ours = seconds([args.printready, "check", "--json", path], args.runs)
        peer = seconds([sys.executable, os.path.join(HERE, "trimesh_check.py"), path], args.runs)
        count = triangles(args.printready, path)
        print(f"| {name} | {count:,} | {ours:.2f} s | {peer:.2f} s | {peer / ours:.1f}x |")


if __name__ == "__main__":
    main()
