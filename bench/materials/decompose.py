#!/usr/bin/python3
"""The material model's error against the glTF BRDF, and where it comes from
(docs/materials.md, "Decomposition").

For each case (a scene with its own materials, a probe, a camera: the reference cases of
../shared/reference/cases without their material override), `pemrender render` makes:

  gltf                   the tracer integrating the glTF 2.0 BRDF: the truth;
  gltf_averaged_diffuse  the same, the diffuse dimmed by its mean share under Fresnel at the
                         view rather than per direction (the renderer's diffuse weight);
  pem                    the renderer's model: cos^s lobes at g(roughness) with the split-sum
                         weights outside the integral;
  balanced_ray_traced    balanced's PEM lookups with each region's visibility traced
                         (`"visibility": "ray_traced"`, 256 rays per light): the lookups' share;
  draft, balanced, high  the PEM renderer (visibility from shadow maps, prefiltered PEMs);
                         balanced against balanced_ray_traced: the shadow maps' share;

each step changes one thing, so the error of each against the previous one is that thing's
share, and against gltf the error so far. Errors over the pixels both cover: relRMSE of
linear RGB, relRMSE of x/(1+x) (which a few blinding highlights do not dominate), and mean
HDR-FLIP (`pemrender diff --json`). The tracer's steps share one seed, so the step within
one estimator (gltf → gltf_averaged_diffuse) carries almost no noise; the tracer's own noise
estimate is printed beside.

    bench/materials/decompose.py [--pemrender build/cli/pemrender] [--shared ../shared]
        [--cases NAME ...] [--samples 256] [--size 256] [--work DIR] [--json rows.jsonl]

Debian's Python 3 with its numpy (python3-numpy; hence /usr/bin/python3). Reads the renderer's EXR output itself
(ZIP-compressed float scanlines, as pemrender writes them).
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_CASES = ("spheres_studio", "helmet_venice", "suzanne_apartment", "boxtextured_spiaggia_exr")
TRACED = ("gltf", "gltf_averaged_diffuse", "pem")
PRESETS = ("draft", "balanced", "high")
STEP_NAMES = {
    "gltf_averaged_diffuse": "diffuse/specular split (Fresnel's share averaged)",
    "pem": "lobes (cos^s at g vs GGX, the weights outside the integral)",
    "balanced_ray_traced": "PEM lookups (balanced, visibility traced)",
    "draft": "PEM method (draft)",
    "balanced": "shadow maps (balanced)",
    "high": "PEM method (high)",
}


def fail(message):
    sys.exit(f"decompose: {message}")


def read_exr(path):
    """RGBA float32 array (h, w, 4) of a scanline EXR with NO, ZIPS or ZIP compression and
    HALF or FLOAT channels."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01":
        fail(f"{path}: not an OpenEXR file")
    pos, attrs = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        end2 = data.index(b"\0", end + 1)
        kind = data[end + 1:end2].decode()
        size = struct.unpack_from("<i", data, end2 + 1)[0]
        attrs[name] = (kind, data[end2 + 5:end2 + 5 + size])
        pos = end2 + 5 + size
    pos += 1
    channels, raw = [], attrs["channels"][1]
    i = 0
    while raw[i] != 0:
        end = raw.index(b"\0", i)
        pixel_type = struct.unpack_from("<i", raw, end + 1)[0]
        channels.append((raw[i:end].decode(), pixel_type))
        i = end + 17
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    compression = attrs["compression"][1][0]
    lines_per_block = {0: 1, 2: 1, 3: 16}.get(compression)
    if lines_per_block is None:
        fail(f"{path}: compression {compression} is not read here")
    blocks = (height + lines_per_block - 1) // lines_per_block
    offsets = struct.unpack_from(f"<{blocks}Q", data, pos)
    dtypes = {1: np.float16, 2: np.float32}
    planes = {name: np.zeros((height, width), np.float32) for name, _ in channels}
    for offset in offsets:
        y, size = struct.unpack_from("<ii", data, offset)
        chunk = data[offset + 8:offset + 8 + size]
        lines = min(lines_per_block, y1 + 1 - y)
        expected = lines * width * sum(np.dtype(dtypes[t]).itemsize for _, t in channels)
        if compression != 0 and size < expected:
            d = np.frombuffer(zlib.decompress(chunk), np.uint8).astype(np.int64)
            t = (np.concatenate(([d[0]], d[0] + np.cumsum(d[1:] - 128))) & 0xFF).astype(np.uint8)
            half = (len(t) + 1) // 2
            out = np.empty_like(t)
            out[0::2], out[1::2] = t[:half], t[half:]
            chunk = out.tobytes()
        at = 0
        for line in range(lines):
            for name, pixel_type in channels:
                dt = np.dtype(dtypes[pixel_type])
                row = np.frombuffer(chunk, dt, width, at)
                planes[name][y - y0 + line] = row.astype(np.float32)
                at += width * dt.itemsize
    alpha = planes.get("A", np.ones((height, width), np.float32))
    return np.stack([planes["R"], planes["G"], planes["B"], alpha], axis=-1)


def rel_rmse(test, truth, covered):
    t, r = test[covered][:, :3].astype(np.float64), truth[covered][:, :3].astype(np.float64)
    return float(np.sqrt(np.mean((t - r) ** 2)) / np.mean(r))


def errors(test, truth):
    covered = (truth[..., 3] > 0.5) & (test[..., 3] > 0.5)
    squash = lambda x: np.concatenate([x[..., :3] / (1.0 + x[..., :3]), x[..., 3:]], axis=-1)
    return {"rel_rmse": rel_rmse(test, truth, covered),
            "rel_rmse_squashed": rel_rmse(squash(test), squash(truth), covered),
            "covered": int(covered.sum())}


def flip(pemrender, test, truth):
    run = subprocess.run([pemrender, "diff", test, truth, "--mask-alpha", "--json", "--fail", "1"],
                         capture_output=True, text=True)
    try:
        return json.loads(run.stdout)["metrics"]["hdr_flip"]["mean"]
    except (ValueError, KeyError) as e:
        fail(f"pemrender diff {test} {truth}: {e}: {run.stdout}{run.stderr}")


def render(pemrender, request, out):
    with open(out + ".json", "w") as f:
        json.dump(request, f)
    start = time.perf_counter()
    run = subprocess.run([pemrender, "render", "--request", out + ".json", "-o", out], capture_output=True,
                         text=True)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        fail(f"render {out}: {run.stderr.strip()}")
    noise = None
    for line in run.stdout.splitlines() + run.stderr.splitlines():
        if "noise_rel_rms" in line:
            noise = float(line.split("noise_rel_rms")[1].split()[0].strip(",:="))
    return seconds, noise


def case_request(shared, name, size):
    with open(os.path.join(shared, "reference", "cases", name + ".json")) as f:
        case = json.load(f)
    request = {k: case[k] for k in ("probe_rotation_deg", "camera", "background") if k in case}
    request["scene"] = os.path.join(shared, case["scene"])
    request["probe"] = os.path.join(shared, case["probe"])
    request["width"] = request["height"] = size
    request["background"] = "transparent"
    return request


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--pemrender", default=os.path.join(REPO, "build", "cli", "pemrender"))
    p.add_argument("--shared", default=os.path.join(REPO, "..", "shared"))
    p.add_argument("--cases", nargs="+", default=list(DEFAULT_CASES))
    p.add_argument("--samples", type=int, default=256, help="tracer samples per pixel and term")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--work", default=None)
    p.add_argument("--json", default=None, help="append one JSON line per case")
    a = p.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="pem_decompose_")
    os.makedirs(work, exist_ok=True)
    for name in a.cases:
        base = case_request(a.shared, name, a.size)
        images, seconds, noise = {}, {}, {}
        for model in TRACED:
            out = os.path.join(work, f"{name}.{model}.exr")
            req = dict(base, quality="reference", samples=a.samples, reference_model=model)
            seconds[model], noise[model] = render(a.pemrender, req, out)
            images[model] = out
        for preset in PRESETS:
            out = os.path.join(work, f"{name}.{preset}.exr")
            seconds[preset], _ = render(a.pemrender, dict(base, quality=preset), out)
            images[preset] = out
        out = os.path.join(work, f"{name}.balanced_ray_traced.exr")
        req = dict(base, quality="balanced", visibility="ray_traced", visibility_samples=256)
        seconds["balanced_ray_traced"], _ = render(a.pemrender, req, out)
        images["balanced_ray_traced"] = out
        pixels = {k: read_exr(v) for k, v in images.items()}
        truth = pixels["gltf"]
        order = list(TRACED[1:]) + ["balanced_ray_traced"] + list(PRESETS)
        previous_of = {"balanced": "balanced_ray_traced", "balanced_ray_traced": "pem", "draft": "pem", "high": "pem"}
        rows = []
        for step in order:
            previous = previous_of.get(step) or TRACED[TRACED.index(step) - 1]
            total = errors(pixels[step], truth)
            own = errors(pixels[step], pixels[previous])
            # The step's share in units of the truth's mean, like the totals.
            own_scale = float(np.mean(pixels[previous][(pixels[previous][..., 3] > 0.5)][:, :3]) /
                              np.mean(truth[(truth[..., 3] > 0.5)][:, :3]))
            rows.append({"step": step, "what": STEP_NAMES[step], "previous": previous,
                         "step_rel_rmse": own["rel_rmse"] * own_scale,
                         "step_rel_rmse_squashed": own["rel_rmse_squashed"],
                         "total_rel_rmse": total["rel_rmse"], "total_rel_rmse_squashed": total["rel_rmse_squashed"],
                         "total_flip": flip(a.pemrender, images[step], images["gltf"]),
                         "seconds": seconds[step]})
        record = {"case": name, "samples": a.samples, "size": a.size, "tracer_noise": noise["gltf"],
                  "tracer_seconds": seconds["gltf"], "rows": rows}
        print(f"\n{name} ({a.size}², tracer {a.samples} samples, noise {100 * (noise['gltf'] or 0):.2f} %, "
              f"{seconds['gltf']:.0f} s)")
        print("| step | what it changes | relRMSE of the step | of x/(1+x) | relRMSE vs glTF | of x/(1+x) | FLIP |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            print(f"| {r['step']} | {r['what']} | {100 * r['step_rel_rmse']:.2f} % | "
                  f"{100 * r['step_rel_rmse_squashed']:.2f} % | {100 * r['total_rel_rmse']:.2f} % | "
                  f"{100 * r['total_rel_rmse_squashed']:.2f} % | {r['total_flip']:.4f} |")
        if a.json:
            with open(a.json, "a") as f:
                f.write(json.dumps(record) + "\n")


if __name__ == "__main__":
    main()
