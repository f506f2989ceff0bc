"""Compares two `printready check --json` reports of the same files (before and after a change):
each model's verdicts (the whole, connectedness, balance, strength, the thesis's baseline) and
counts (pieces, groups, floating groups) must be the same; the main figures that moved by more
than --tolerance (relative) are listed. Exits 1 when a verdict or a count changed.

    python3 benches/peer/verdict_diff.py BEFORE.json AFTER.json [--tolerance 0.01]
"""

import argparse
import json
import sys

VERDICTS = [
    ("whole", ("approved",)),
    ("connectedness", ("connectedness", "approved")),
    ("balance", ("balance", "approved")),
    ("strength", ("strength", "approved")),
    ("thesis", ("strength", "thesis", "approved")),
    ("pieces", ("connectedness", "components")),
    ("groups", ("connectedness", "groups")),
    ("floating groups", ("connectedness", "floating_groups")),
    ("error", ("error",)),
]
FIGURES = [
    ("mass g", ("balance", "mass_g")),
    ("margin mm", ("balance", "margin_mm")),
    ("tip angle deg", ("balance", "tip_angle_deg")),
    ("least safety", ("strength", "min_safety_factor")),
    ("thinnest mm", ("strength", "min_thickness_mm")),
    ("thesis weakness", ("strength", "thesis", "max_weakness")),
    ("elements' least safety", ("strength", "finite_elements", "min_safety_factor")),
    ("buckling load factor", ("strength", "finite_elements", "buckling", "load_factor")),
]


def field(model, path):
    for key in path:
        if not isinstance(model, dict) or key not in model:
            return None
        model = model[key]
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--tolerance", type=float, default=0.01)
    args = parser.parse_args()
    before, after = ({m["file"]: m for m in json.load(open(p))["models"]} for p in (args.before, args.after))
    changed = 0
    for file in sorted(set(before) | set(after)):
        if file not in before or file not in after:
            print(f"{file}: only in {'after' if file in after else 'before'}")
            changed += 1
            continue
        old, new = before[file], after[file]
        for name, path in VERDICTS:
            if field(old, path) != field(new, path):
                print(f"{file}: {name} {field(old, path)} -> {field(new, path)}")
                changed += 1
        for name, path in FIGURES:
            a, b = field(old, path), field(new, path)
            if a is None or b is None:
                continue
            if abs(a - b) > args.tolerance * max(abs(a), abs(b), 1e-12):
                print(f"{file}: {name} {a} -> {b} ({(b - a) / max(abs(a), 1e-12):+.1%})")
    print(f"{len(before)} models before, {len(after)} after; {changed} verdicts or counts changed")
    sys.exit(1 if changed else 0)


if __name__ == "__main__":
    main()
