#!/usr/bin/env bash
# Line coverage of printready's own code by each target's corpus (fuzz/corpus/<target>, grown by
# run.sh): cargo fuzz coverage replays it in a build with -C instrument-coverage, and llvm-cov
# (rustup's llvm-tools component) reports per file, the registry's crates left out.
# Usage: fuzz/coverage.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj obj_mtl stl ply threemf profile mesh)
llvm_cov=$(find "$(rustc --print sysroot)" -name llvm-cov -type f | head -1)
[ -n "$llvm_cov" ] || { echo "no llvm-cov: rustup component add llvm-tools"; exit 1; }
host=$(rustc -vV | sed -n 's/^host: //p')
for target in "${targets[@]}"; do
  work=${FUZZ_WORK:-$PWD}
  cargo fuzz coverage --sanitizer none "$target" "$work/corpus/$target" >/dev/null 2>&1
  echo "== $target"
  # Per file of ours that the target reached: lines, lines missed, line coverage.
  "$llvm_cov" report "target/$host/coverage/$host/release/$target" \
    -instr-profile="coverage/$target/coverage.profdata" \
    -ignore-filename-regex='\.cargo/registry|/rustc/|fuzz_targets' |
    awk 'BEGIN { printf "%-34s %6s %6s %8s\n", "file", "lines", "missed", "covered" }
      $1 == "TOTAL" || ($8 > $9 && $8 ~ /^[0-9]+$/) { printf "%-34s %6s %6s %8s\n", $1, $8, $9, $10 }'
done
