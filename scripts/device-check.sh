#!/usr/bin/env bash
# The same frames on another Vulkan device as on lavapipe. `render` renders the check set
# (the default scene, and each public reference case where ../shared/reference is beside
# the repository) at one preset on one device, with the validation layer on; `compare`
# diffs two such folders frame by frame (`pemrender diff`: relRMSE, mean FLIP) and against
# the references. Fails on a failed render, a validation message, or a frame over the
# limits (relRMSE between the devices above 1 %, or mean FLIP above 0.02).
#
#   scripts/device-check.sh render PEMRENDER DEVICE OUT_DIR [QUALITY]
#   scripts/device-check.sh compare PEMRENDER DIR_A DIR_B
#
# DEVICE is a substring of the device's name (`pemrender devices`), e.g. llvmpipe or NVIDIA.
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
shared="$(cd "$here/.." && pwd)/shared"
max_rel_rmse=0.01
max_flip=0.02

cases() {
  echo default
  if [ -d "$shared/reference/cases" ]; then
    for f in "$shared"/reference/cases/*.json; do basename "$f" .json; done
  fi
}

render() {
  local pem device="$2" out quality="${4:-balanced}"
  pem="$(realpath "$1")"
  mkdir -p "$3"
  out="$(cd "$3" && pwd)"
  "$pem" devices --device "$device" > "$out/device.txt" 2>&1
  local failed=0
  for c in $(cases); do
    local args=(--quality "$quality" --device "$device" -o "$out/$c.exr")
    if [ "$c" = default ]; then
      args+=(--size 256x256)
    else
      args+=(--request "reference/cases/$c.json")
    fi
    # Reference requests name their assets relative to ../shared.
    if ! (cd "$shared" 2>/dev/null || cd "$here"; PEM_VALIDATION=1 "$pem" render "${args[@]}") > "$out/$c.log" 2>&1; then
      echo "device-check: $c failed to render on $device: $(tail -1 "$out/$c.log")" >&2
      failed=1
    elif grep -q "Vulkan validation" "$out/$c.log"; then
      echo "device-check: $c: validation messages on $device (see $out/$c.log)" >&2
      failed=1
    fi
  done
  echo "device-check: rendered $(cases | wc -l) frames at $quality on $(head -1 "$out/device.txt")"
  return $failed
}

metric() {  # a metric of a `pemrender diff --json` report on stdin: rel_rmse, or flip's mean
  python3 -c 'import json, sys
m = json.load(sys.stdin)["metrics"]
print("%.3g" % (m["flip"]["mean"] if sys.argv[1] == "flip" else m[sys.argv[1]]))' "$1"
}

compare() {
  local pem a b failed=0
  pem="$(realpath "$1")" a="$(cd "$2" && pwd)" b="$(cd "$3" && pwd)"
  printf '| case | relRMSE between | mean FLIP between | relRMSE to the reference, %s | the same, %s |\n|---|---|---|---|---|\n' \
    "$(basename "$a")" "$(basename "$b")"
  for c in $(cases); do
    if [ ! -f "$a/$c.exr" ] || [ ! -f "$b/$c.exr" ]; then
      echo "device-check: $c is missing from $a or $b" >&2
      failed=1
      continue
    fi
    local report rel flip ref_a="-" ref_b="-"
    report="$("$pem" diff "$b/$c.exr" "$a/$c.exr" --json || true)"
    rel="$(metric rel_rmse <<< "$report")"
    flip="$(metric flip <<< "$report")"
    if [ "$c" != default ]; then
      # diff's exit code is its verdict at its own thresholds; only the figure counts here.
      ref_a="$(metric rel_rmse <<< "$("$pem" diff "$a/$c.exr" "$shared/reference/cases/$c.exr" --mask-alpha --json || true)")"
      ref_b="$(metric rel_rmse <<< "$("$pem" diff "$b/$c.exr" "$shared/reference/cases/$c.exr" --mask-alpha --json || true)")"
    fi
    printf '| %s | %s | %s | %s | %s |\n' "$c" "$rel" "$flip" "$ref_a" "$ref_b"
    if python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) <= float(sys.argv[3]) and float(sys.argv[2]) <= float(sys.argv[4]) else 1)' \
        "$rel" "$flip" "$max_rel_rmse" "$max_flip"; then :; else
      echo "device-check: $c differs between the devices (relRMSE $rel, mean FLIP $flip)" >&2
      failed=1
    fi
  done
  return $failed
}

case "${1:-}" in
  render) shift; [ $# -ge 3 ] || { sed -n 9,12p "$0"; exit 2; }; render "$@" ;;
  compare) shift; [ $# -eq 3 ] || { sed -n 9,12p "$0"; exit 2; }; compare "$@" ;;
  *) sed -n 2,12p "$0"; exit 2 ;;
esac
