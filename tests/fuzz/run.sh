#!/usr/bin/env bash
# Builds the fuzz targets (tests/fuzz/CMakeLists.txt, clang + libFuzzer + ASan/UBSan) and runs
# each for SECONDS_PER_TARGET seconds (default 600), at the lowest priority, one job each, on a
# scratch copy of its seed corpus (the repository's corpus is never written). Prints, per target,
# the executions, executions per second, seconds and crashes; exits non-zero when any target
# crashed, hung, ran out of memory or reported undefined behaviour.
#
#   tests/fuzz/run.sh [SECONDS_PER_TARGET]
#
# Environment: CORRODE_FUZZ_BUILD (build folder, default /tmp/build-fuzz), CORRODE_FUZZ_WORK
# (scratch corpora, logs and crash inputs, default $CORRODE_FUZZ_BUILD/runs), CORRODE_FUZZ_TARGETS
# (space-separated subset, e.g. "fields seawater"), CORRODE_FUZZ_PARALLEL (targets at a time, 1).
set -u
seconds=${1:-600}
here=$(cd "$(dirname "$0")" && pwd)
build=${CORRODE_FUZZ_BUILD:-/tmp/build-fuzz}
work=${CORRODE_FUZZ_WORK:-$build/runs}
parallel=${CORRODE_FUZZ_PARALLEL:-1}
targets=${CORRODE_FUZZ_TARGETS:-$(cd "$here" && ls fuzz_*.cpp | sed 's/^fuzz_//; s/\.cpp$//')}

nice -n 19 cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++ >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 2; }
nice -n 19 cmake --build "$build" -j2 >"$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 2; }

run_target() {
  local name=$1 dir=$work/$1
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  cp "$here/corpus/$name/"* "$dir/corpus/" 2>/dev/null
  local start=$(date +%s)
  # -jobs=1 runs the fuzzing in a child process logging to fuzz-0.log; the parent only waits.
  (cd "$dir" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    nice -n 19 "$build/fuzz_$name" -jobs=1 -workers=1 -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" \
      "$dir/corpus" >"$dir/driver.log" 2>&1)
  echo $(( $(date +%s) - start )) >"$dir/seconds"
}

summarise() {
  local name=$1 dir=$work/$1 log=$work/$1/fuzz-0.log
  local execs rate crashes
  execs=$(awk '/^stat::number_of_executed_units:/ {n = $2} END {print n}' "$log" 2>/dev/null)
  rate=$(awk '/^stat::average_exec_per_sec:/ {n = $2} END {print n}' "$log" 2>/dev/null)
  crashes=$(ls "$dir/artifacts" | wc -l)
  printf '%-14s executions %10s  exec/s %7s  seconds %5s  corpus %5s  crashes %s\n' "$name" "${execs:-?}" \
    "${rate:-?}" "$(cat "$dir/seconds")" "$(ls "$dir/corpus" | wc -l)" "$crashes"
  if [ "$crashes" -gt 0 ] || ! grep -q 'stat::number_of_executed_units' "$log" 2>/dev/null; then
    ls "$dir/artifacts" | sed "s|^|    $dir/artifacts/|"
    grep -m1 -h -E 'ERROR: (AddressSanitizer|libFuzzer)|runtime error|unexpected|non-finite|deadly signal' "$log" |
      sed 's/^/    /'
    return 1
  fi
}

set -- $targets
while [ $# -gt 0 ]; do
  batch=()
  for _ in $(seq "$parallel"); do
    [ $# -gt 0 ] || break
    batch+=("$1")
    shift
  done
  for name in "${batch[@]}"; do run_target "$name" & done
  wait
done

failed=0
for name in $targets; do summarise "$name" || failed=1; done
exit $failed
