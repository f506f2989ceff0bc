"""What the scripts of benches/peer share: the printready binary they run (`--printready`, the
release build in cargo's target folder by default) and how many runs they take the median of."""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def parser(doc):
    """An argument parser described by the script's `doc`, with --printready and --runs."""
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(HERE, "..", "..", "target"))
    parsing = argparse.ArgumentParser(description=doc.splitlines()[0])
    parsing.add_argument("--printready", default=os.path.join(target, "release", "printready"))
    parsing.add_argument("--runs", type=int, default=3)
    return parsing


def parse(parsing):
    """The arguments, once the printready binary is known to be there."""
    args = parsing.parse_args()
    if not os.path.isfile(args.printready):
        sys.exit(f"{args.printready}: no printready binary (cargo build --release)")
    return args
