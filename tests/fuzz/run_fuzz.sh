#!/usr/bin/env bash
# Runs the libFuzzer targets of a SWIFTLET_FUZZ build one after the other (one process each),
# SECONDS of fuzzing per target, and fails if any found a crash, leak, UB report or timeout.
#   run_fuzz.sh BUILD_DIR SECONDS [TARGET...]      (no TARGET: every BUILD_DIR/bin/fuzz_*)
# Each target's corpus grows in BUILD_DIR/corpus/<target>, seeded read-only from the committed
# tests/fuzz/corpus/<target> and tests/fuzz/regressions/<target>; what it finds goes to
# BUILD_DIR/artifacts/<target>/ (crash-*, leak-*, timeout-*, oom-*), its output to
# BUILD_DIR/logs/<target>.log. To reproduce a find: BUILD_DIR/bin/fuzz_<target> ARTIFACT.
set -uo pipefail

build=$1
seconds=$2
shift 2
here="$(cd "$(dirname "$0")" && pwd)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for bin in "$build"/bin/fuzz_*; do targets+=("${bin##*/fuzz_}"); done
fi

failed=()
summary=()
for t in "${targets[@]}"; do
  bin="$build/bin/fuzz_$t"
  [ -x "$bin" ] || { echo "run_fuzz: no fuzz target $bin" >&2; failed+=("$t"); continue; }
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts" "$build/logs"
  seeds=("$here/corpus/$t")
  [ -d "$here/regressions/$t" ] && seeds+=("$here/regressions/$t")
  echo "run_fuzz: $t for ${seconds}s (corpus $corpus, log $log)"
  # -timeout: one input taking longer is a hang; -rss_limit_mb: libFuzzer's default, spelled out.
  # OpenCV writes each undecodable header to std::cerr: dropped from the log.
  "$bin" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" 2>&1 | grep -v -e "^imdecode_(''): can't read header" -e '^$' > "$log"
  rc=${PIPESTATUS[0]}
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  found=$(find "$artifacts" -type f | wc -l)
  summary+=("$(printf '%-12s %10s execs %8s exec/s %6s corpus files  rc %s  artifacts %s' "$t" "${execs:-?}" \
    "${rate:-?}" "$(find "$corpus" -type f | wc -l)" "$rc" "$found")")
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    failed+=("$t")
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*fuzz property failed|artifact_prefix|Test unit written)' "$log" | head -20
    ls "$artifacts"
  fi
done

echo "run_fuzz: ${seconds}s per target"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "run_fuzz: FAILED: ${failed[*]} (see $build/logs/ and $build/artifacts/)" >&2
  exit 1
fi
echo "run_fuzz: no crash, leak, UB report or timeout"
