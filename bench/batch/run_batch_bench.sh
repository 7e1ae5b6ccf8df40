#!/usr/bin/env bash
# Batch benchmark (docs/performance.md, "Batches"): COUNT thumbnails at 256², one probe,
# six named views per scene, made three ways, each from cold:
#   batch     one `pemrender batch` process over a manifest (at each --jobs of JOBS)
#   separate  one `pemrender render` process per thumbnail, one after another
#   service   `pemrender serve` on 127.0.0.1, the probe and each scene uploaded once, one
#             POST /v1/renders per thumbnail, CLIENTS requests at a time (a fresh service each)
# The cameras of the separate renders and the service come from the batch's JSON events,
# so all three render the same frames. The shared machine's speed drifts over minutes, so
# the runs are interleaved: each of ROUNDS rounds runs the batch at every JOBS, the service
# at every CLIENTS and one ROUNDS-th of the separate processes; compare the medians of the
# batch and the service with the sum of the separate shares. Prints one JSON line per run,
# with how many outputs have the batch's pixels (the PNGs' image data compared), and writes
# them to WORK/results.jsonl.
#
#   bench/batch/run_batch_bench.sh [BUILD_DIR] [WORK_DIR] [JOBS] [CLIENTS] [ROUNDS (4)]
#   PEM_BENCH_SCENES=public (default: the public scenes) | helmet (distinct copies of DamagedHelmet.glb)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(realpath "${1:-build}")
work=${2:-/tmp/pem-batch-bench}
jobs_list=${3:-"1 2 3"}
clients_list=${4:-"1 2"}
rounds=${5:-4}
count=${PEM_BENCH_COUNT:-100}
port=${PEM_BENCH_PORT:-18490}
assets=$(realpath ../shared/assets)
probe=$assets/probes/venice.hdr
pemrender=$build/cli/pemrender
views="front back left right top three-quarter"

rm -rf "$work"
mkdir -p "$work"/{requests,bodies,separate,service}
work=$(realpath "$work")
now() { date +%s.%N; }
since() { python3 -c "import sys; print(round($(now) - $1, 2))"; }

case ${PEM_BENCH_SCENES:-public} in
  public)
    scenes=()
    for s in DamagedHelmet/glTF-Binary/DamagedHelmet.glb Suzanne/glTF/Suzanne.gltf \
             MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb SpherePlane/SpherePlane.gltf \
             MirrorSphere/MirrorSphere.gltf BoxTextured/glTF-Binary/BoxTextured.glb Box/glTF-Binary/Box.glb \
             BoxInterleaved/glTF-Binary/BoxInterleaved.glb MultiUVTest/glTF-Binary/MultiUVTest.glb \
             OrientationTest/glTF-Binary/OrientationTest.glb SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf \
             TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb \
             TextureTransformTest/glTF/TextureTransformTest.gltf Triangle/glTF/Triangle.gltf \
             TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf UnlitTest/glTF-Binary/UnlitTest.glb \
             DamagedHelmet/glTF/DamagedHelmet.gltf; do
      scenes+=("$assets/scenes/$s")
    done ;;
  helmet)
    mkdir -p "$work/helmets"
    scenes=()
    # Each copy names itself in its JSON chunk, so the service's content ids (and its result
    # cache) tell them apart as they would different assets.
    for i in $(seq -w 1 $(( (count + 5) / 6 ))); do
      python3 - "$assets/scenes/DamagedHelmet/glTF-Binary/DamagedHelmet.glb" "$work/helmets/helmet-$i.glb" "$i" <<'PY'
import json, struct, sys
data = open(sys.argv[1], "rb").read()
length = struct.unpack_from("<I", data, 12)[0]
doc = json.loads(data[20:20 + length])
doc["asset"]["extras"] = {"copy": sys.argv[3]}
text = json.dumps(doc).encode()
text += b" " * (-len(text) % 4)
rest = data[20 + length:]
out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + len(rest)) + struct.pack("<I4s", len(text), b"JSON") + text + rest
open(sys.argv[2], "wb").write(out)
PY
      scenes+=("$work/helmets/helmet-$i.glb")
    done ;;
  *) echo "PEM_BENCH_SCENES must be public or helmet" >&2; exit 2 ;;
esac

# The manifest: each scene from each view, the first COUNT of them.
n=0
for s in "${scenes[@]}"; do
  for v in $views; do
    [ "$n" -lt "$count" ] || break 2
    printf '{"scene": "%s", "probe": "%s", "width": 256, "height": 256, "view": "%s", "output": "batch/%03d.png"}\n' \
      "$s" "$probe" "$v" "$n" >> "$work/manifest.jsonl"
    n=$((n + 1))
  done
done

record() { echo "$1" | tee -a "$work/results.jsonl"; }

run_batches() {
  for j in $jobs_list; do
    rm -rf "$work/batch"
    start=$(now)
    "$pemrender" batch --jobs "$j" --json "$work/manifest.jsonl" > "$work/events-$j.jsonl" 2> "$work/batch-$j.log" || true
    seconds=$(since "$start")
    done_count=$(grep -c '"event":"done"' "$work/events-$j.jsonl" || true)
    record "{\"run\":\"batch\",\"round\":$round,\"jobs\":$j,\"items\":$n,\"done\":$done_count,\"seconds\":$seconds}"
  done
}

# How many of the outputs in folder $1 have the latest batch's pixels.
identical() {
  python3 - "$work/batch" "$1" <<'PY'
import os, struct, sys
def image_data(path):
    data, pos, out = open(path, "rb").read(), 8, b""
    while pos < len(data):
        size, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"IDAT":
            out += data[pos + 8:pos + 8 + size]
        pos += 12 + size
    return out
reference, other = sys.argv[1], sys.argv[2]
print(sum(os.path.exists(f"{other}/{name}") and image_data(f"{reference}/{name}") == image_data(f"{other}/{name}")
          for name in os.listdir(reference)))
PY
}

# Each item as a request of its own, with the camera the batch framed it with.
write_requests() {
  python3 - "$work" "${jobs_list%% *}" <<'PY'
import json, sys
work, jobs = sys.argv[1], sys.argv[2]
items = [json.loads(l) for l in open(f"{work}/manifest.jsonl")]
for line in open(f"{work}/events-{jobs}.jsonl"):
    e = json.loads(line)
    if e["event"] != "done":
        continue
    item = items[e["index"]]
    request = {k: item[k] for k in ("scene", "probe", "width", "height")}
    request["camera"] = e["camera"]
    json.dump(request, open(f"{work}/requests/{e['index']:03d}.json", "w"))
PY
}

# The round-th of `rounds` shares of the separate processes, in request order.
run_separate_share() {
  mkdir -p "$work/separate"
  local requests=("$work"/requests/*.json)
  local first=$(( ${#requests[@]} * (round - 1) / rounds )) last=$(( ${#requests[@]} * round / rounds ))
  start=$(now)
  for r in "${requests[@]:first:last - first}"; do
    "$pemrender" render --request "$r" -o "$work/separate/$(basename "$r" .json).png" 2>> "$work/separate.log" || true
  done
  seconds=$(since "$start")
  separate_total=$(python3 -c "print(round($separate_total + $seconds, 2))")
  record "{\"run\":\"separate\",\"round\":$round,\"items\":$((last - first)),\"seconds\":$seconds}"
}

# A .glb is one body; a .gltf goes with every file of its folder, each part named by its URI.
upload_scene() {
  if [[ $1 == *.glb ]]; then
    curl -sf -H 'Content-Type: model/gltf-binary' --data-binary @"$1" "http://127.0.0.1:$port/v1/scenes"
  else
    local parts=()
    for f in "$(dirname "$1")"/*; do
      case $f in *.gltf|*.bin|*.png|*.jpg|*.jpeg) parts+=(-F "$(basename "$f")=@$f") ;; esac
    done
    curl -sf "${parts[@]}" "http://127.0.0.1:$port/v1/scenes"
  fi
}
id_of() { sed -n 's/.*"id" *: *"\([^"]*\)".*/\1/p'; }

# A fresh service for each concurrency, so no run finds another's results cached.
run_service() {
  for c in $clients_list; do
    rm -rf "$work/service" "$work/cache-$c"
    mkdir -p "$work/service"
    start=$(now)
    "$pemrender" serve --listen "127.0.0.1:$port" --cache-dir "$work/cache-$c" >/dev/null 2> "$work/serve-$c.log" &
    server=$!
    trap 'kill $server 2>/dev/null || true' EXIT
    for _ in $(seq 200); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.05; done
    probe_id=$(curl -sf -H 'Content-Type: image/vnd.radiance' --data-binary @"$probe" "http://127.0.0.1:$port/v1/probes" | id_of)
    : > "$work/scene-ids"
    for s in $(python3 -c 'import json,sys; print("\n".join(sorted({json.loads(l)["scene"] for l in open(sys.argv[1])})))' \
               "$work/manifest.jsonl"); do
      echo "$s $(upload_scene "$s" | id_of)" >> "$work/scene-ids"
    done
    python3 - "$work" "$probe_id" <<'PY'
import glob, json, os, sys
work, probe_id = sys.argv[1], sys.argv[2]
ids = dict(line.split() for line in open(f"{work}/scene-ids"))
for path in glob.glob(f"{work}/requests/*.json"):
    r = json.load(open(path))
    r["scene"], r["probe"] = ids[r["scene"]], probe_id
    json.dump(r, open(f"{work}/bodies/{os.path.basename(path)}", "w"))
PY
    renders_start=$(now)
    ls "$work"/bodies/*.json | xargs -P "$c" -I{} sh -c \
      'curl -sf -o "$1/service/$(basename "$2" .json).png" -H "Content-Type: application/json" --data-binary @"$2" \
         "http://127.0.0.1:$3/v1/renders" || echo "failed: $2" >&2' _ "$work" {} "$port"
    renders=$(since "$renders_start")
    seconds=$(since "$start")
    kill -TERM $server
    wait $server || true
    trap - EXIT
    record "{\"run\":\"service\",\"round\":$round,\"clients\":$c,\"items\":$(ls "$work"/bodies | wc -l),\"done\":$(ls "$work"/service | wc -l),\"identical\":$(identical "$work/service"),\"seconds\":$seconds,\"renders_seconds\":$renders}"
  done
}

rm -rf "$work/separate"
separate_total=0
for round in $(seq "$rounds"); do
  run_batches
  [ "$round" -gt 1 ] || write_requests
  run_service
  run_separate_share
done
record "{\"run\":\"separate total\",\"items\":$(ls "$work"/requests | wc -l),\"done\":$(ls "$work"/separate | wc -l),\"identical\":$(identical "$work/separate"),\"seconds\":$separate_total}"
