#!/usr/bin/env bash
# Load benchmark of the service (docs/performance.md, "Service under load"): POST
# /v1/renders on loopback with wrk at several client concurrencies and sizes, warm caches,
# every request a new view; then the same frames through the renderer in one process
# (bench_render) as the baseline. Bounded: each run lasts DURATION seconds.
#
#   bench/load/run_load.sh [BUILD_DIR] [DURATION] [SIZES] [CONCURRENCIES] [RENDERERS]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
duration=${2:-60}
sizes=${3:-"256 512"}
concurrencies=${4:-"1 4 16"}
renderers=${5:-1}
port=${PEM_LOAD_PORT:-18480}
helmet=../shared/assets/scenes/DamagedHelmet/glTF-Binary/DamagedHelmet.glb
probe_file=../shared/assets/probes/venice.hdr
command -v wrk >/dev/null || { echo "wrk is missing (apt-get install wrk)" >&2; exit 1; }

peak_rss_mib() { awk '/VmHWM/ {printf "%.0f", $2 / 1024}' "/proc/$1/status"; }

run=0
for r in $renderers; do
  "$build/cli/pemrender" serve --listen "127.0.0.1:$port" --concurrent-renders "$r" --queue-length 64 \
    --deadline-ms 120000 >/dev/null 2>/tmp/pem-load-server.log &
  server=$!
  trap 'kill $server 2>/dev/null || true' EXIT
  for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
  scene=default probe=default centre="0,0.5,0" distance=5
  if [ -f "$helmet" ]; then
    scene=$(curl -sf -H 'Content-Type: model/gltf-binary' --data-binary @"$helmet" "http://127.0.0.1:$port/v1/scenes" |
      python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
    probe=$(curl -sf -H 'Content-Type: image/vnd.radiance' --data-binary @"$probe_file" "http://127.0.0.1:$port/v1/probes" |
      python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
    read -r centre distance < <(curl -sf "http://127.0.0.1:$port/v1/scenes/$scene" | python3 -c '
import json, math, sys
b = json.load(sys.stdin)["bounds"]
c = [(lo + hi) / 2 for lo, hi in zip(b["min"], b["max"])]
r = math.dist(b["min"], b["max"]) / 2
print(",".join(f"{v:.6f}" for v in c), f"{1.1 * r / math.sin(math.radians(20)):.6f}")')
  fi
  for size in $sizes; do
    # Warm: the probe's stacks, the scene and the shadow maps are built once here.
    curl -sf -o /dev/null -H 'Content-Type: application/json' \
      -d "{\"scene\":\"$scene\",\"probe\":\"$probe\",\"width\":$size,\"height\":$size}" "http://127.0.0.1:$port/v1/renders"
    for c in $concurrencies; do
      threads=$(( c < 2 ? 1 : 2 ))
      run=$((run + 1))
      result=$(PEM_RUN=$run PEM_SCENE=$scene PEM_PROBE=$probe PEM_SIZE=$size PEM_CENTRE=$centre PEM_DISTANCE=$distance \
        wrk -t "$threads" -c "$c" -d "${duration}s" --timeout 120s -s bench/load/renders.lua \
        "http://127.0.0.1:$port/v1/renders" | sed -n 's/^RESULT //p')
      served=$(curl -sf "http://127.0.0.1:$port/metrics" | awk '/^pemrender_cache_hits_total\{cache="results"\}/ {print $2}')
      echo "{\"renderers\":$r,\"result_cache_hits_so_far\":${served:-0},\"size\":$size,\"concurrency\":$c,\"peak_rss_mib\":$(peak_rss_mib $server),\"wrk\":$result}"
    done
  done
  kill -TERM $server
  wait $server || true
  trap - EXIT
done
if [ -x "$build/bench/bench_render" ]; then
  for size in $sizes; do
    echo "baseline bench_render --size $size:" >&2
    "$build/bench/bench_render" --views 8 --size "$size" --quality balanced >&2
  done
fi
