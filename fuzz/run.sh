#!/usr/bin/env bash
# Runs each fuzz target for SECONDS (default 600) one after another, then says per target how many
# inputs ran and what libFuzzer covered. The corpus grows in fuzz/corpus/ (kept between runs, not
# committed); a crash or hang is written to fuzz/artifacts/<target>/ and fails the run: once it is
# fixed, its input goes to crates/fuzz-checks/regressions/<target>/, which the test suite replays.
# Usage: fuzz/run.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-600}
shift $(($# > 0 ? 1 : 0))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj obj_mtl stl profile mesh)

cargo fuzz build --sanitizer none -O
mkdir -p logs
failed=0
for target in "${targets[@]}"; do
  case $target in obj | obj_mtl | mesh) dict=obj ;; *) dict=$target ;; esac
  mkdir -p "corpus/$target"
  echo "fuzzing $target for $seconds s"
  # -timeout: an input slower than a minute is a hang; -rss_limit_mb: more than 4 GB is a leak or a
  # runaway allocation (the app's own limit for a model is far below).
  if ! cargo fuzz run --sanitizer none -O "$target" "corpus/$target" "seeds/$target" -- \
      -dict="dicts/$dict.dict" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 -max_len=65536 \
      -print_final_stats=1 > "logs/$target.log" 2>&1; then
    failed=1
    grep -E "panicked|ERROR|SUMMARY|Test unit written" "logs/$target.log" || true
  fi
done

echo "target    executions  exec/s  edges covered / instrumented  features  corpus"
for target in "${targets[@]}"; do
  log="logs/$target.log"
  instrumented=$(grep -oP 'Loaded 1 modules +\(\K[0-9]+' "$log" | head -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  runs=$(grep -oP 'number_of_executed_units: +\K[0-9]+' "$log" || echo "?")
  speed=$(grep -oP 'average_exec_per_sec: +\K[0-9]+' "$log" || echo "?")
  cov=$(grep -oP 'cov: \K[0-9]+' <<< "$last")
  ft=$(grep -oP 'ft: \K[0-9]+' <<< "$last")
  corp=$(grep -oP 'corp: \K[0-9]+' <<< "$last")
  printf '%-9s %10s  %6s  %7s / %-20s %8s  %6s\n' "$target" "$runs" "$speed" "$cov" "$instrumented" "$ft" "$corp"
done
exit $failed
