#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each, JOBS at a time, from seeds made by make_seeds.py
# (the corpus grows in BUILD/corpus/TARGET across runs). Fails when a target finds a
# crash, a leak or a timeout; the input is left as BUILD/artifacts/TARGET/crash-*.
# BUILD is $PEM_FUZZ_BUILD, build-check (the `check` preset) unless set.
# libFuzzer's per-input timeout is wall-clock, so it is generous: on a shared 2-core
# machine a 10 s limit was hit by an input that runs in 0.7 s of CPU.
#
#   fuzz/run_fuzz.sh [SECONDS] [JOBS] [TARGET ...]     (after: cmake --preset check && cmake --build --preset fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=${2:-2}
shift $(( $# < 2 ? $# : 2 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_render_request fuzz_batch_manifest fuzz_multipart fuzz_probe fuzz_gltf)
build=${PEM_FUZZ_BUILD:-build-check}
seeds=$build/seeds
[ -d "$seeds" ] || /usr/bin/python3 fuzz/make_seeds.py "$seeds" ../shared/assets >/dev/null

run_one() {
  local t=$1
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t"
  if "$build/fuzz/$t" "$build/corpus/$t" "$seeds/$t" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$build/artifacts/$t/" >"$build/$t.log" 2>&1; then
    echo "$t: $(grep -E '^stat::number_of_executed_units' "$build/$t.log" | awk '{print $2}') runs," \
         "$(grep -oE 'cov: [0-9]+' "$build/$t.log" | tail -1), no crash in ${seconds} s"
  else
    echo "$t: FAILED (log $build/$t.log)"
    grep -E 'ERROR|SUMMARY|Test unit written' "$build/$t.log" | head -5
    return 1
  fi
}

status=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
