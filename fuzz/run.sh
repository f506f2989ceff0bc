#!/usr/bin/env bash
# Runs each fuzz target for SECONDS (default 600) one after another, then says per target how many
# inputs ran and what libFuzzer covered. The corpus grows in $FUZZ_WORK/corpus (fuzz/ unless set;
# kept between runs, not committed); a crash or hang is written to fuzz/artifacts/<target>/ and
# fails the run: once fixed, its input goes to crates/fuzz-checks/regressions/<target>/, which the
# test suite replays. FUZZ_TARGET_DIR moves the instrumented build.
# Usage: fuzz/run.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-600}
shift $(($# > 0 ? 1 : 0))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj obj_mtl stl ply threemf gltf profile mesh)
work=${FUZZ_WORK:-$PWD}
build=(--sanitizer none -O)
[ -z "${FUZZ_TARGET_DIR:-}" ] || build+=(--target-dir "$FUZZ_TARGET_DIR")

cargo fuzz build "${build[@]}"
mkdir -p "$work/logs"
failed=0
for target in "${targets[@]}"; do
  case $target in obj | obj_mtl | mesh) dict=obj ;; *) dict=$target ;; esac
  # The OBJ reader starts from the bundled models themselves; the other seeds are made from them.
  seeds=seeds/$target
  [ "$target" != obj ] || seeds=../assets/models
  # Every input that once crashed seeds the search too: its neighbours may still.
  regressions=()
  [ ! -d "../crates/fuzz-checks/regressions/$target" ] || regressions=("../crates/fuzz-checks/regressions/$target")
  log=$work/logs/$target.log
  mkdir -p "$work/corpus/$target"
  echo "fuzzing $target for $seconds s"
  # -timeout: an input slower than a minute is a hang; -rss_limit_mb: more than 4 GB is a leak or a
  # runaway allocation (the app's own limit for a model is far below).
  if ! cargo fuzz run "${build[@]}" "$target" "$work/corpus/$target" "$seeds" "${regressions[@]}" -- \
    -dict="dicts/$dict.dict" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 -max_len=65536 \
    -print_final_stats=1 >"$log" 2>&1; then
    failed=1
    grep -E "panicked|ERROR|SUMMARY|Test unit written|Base64" "$log" || tail -20 "$log"
  fi
done

echo "target    executions  exec/s  edges covered / instrumented  features  corpus"
for target in "${targets[@]}"; do
  log=$work/logs/$target.log
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  printf '%-9s %10s  %6s  %7s / %-20s %8s  %6s\n' "$target" \
    "$(grep -oP 'number_of_executed_units: +\K[0-9]+' "$log" || echo '?')" \
    "$(grep -oP 'average_exec_per_sec: +\K[0-9]+' "$log" || echo '?')" \
    "$(grep -oP 'cov: \K[0-9]+' <<<"$last" || echo '?')" \
    "$(grep -oP 'Loaded 1 modules +\(\K[0-9]+' "$log" | head -1)" \
    "$(grep -oP 'ft: \K[0-9]+' <<<"$last" || echo '?')" \
    "$(grep -oP 'corp: \K[0-9]+' <<<"$last" || echo '?')"
done
exit $failed
