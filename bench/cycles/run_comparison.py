#!/usr/bin/env python3
"""pemrender against Blender Cycles on the public reference cases (docs/performance.md,
"Against Blender Cycles"). For each Lambert case of ../shared/reference/cases, side by
side, one cold process each, wall time measured around the process:

  pemrender  `pemrender render --request REQUEST --quality Q -o OUT.exr`, the request made
             from the case JSON (its paths relative to the shared folder);
  Cycles     `blender -b ... -P render_case.py -- CASE.json OUT.exr SAMPLES`, the case
             rendered the way its reference image was made, at SAMPLES per pixel;

then the error of each against the case's 2048-sample reference image
(`pemrender diff --mask-alpha --json`: relRMSE over the covered pixels, mean FLIP).
Prints a Markdown table and writes one JSON line per case to --json.

--noise checks the Cycles side: a second render of each case with another seed (not
timed) gives the noise of one SAMPLES-sample image, n = relRMSE(a, b)/sqrt(2). Rendered
under the conventions, Cycles' error e against the reference is that noise and the
reference's own (r): the bias left, sqrt(max(0, e^2 - n^2 - r^2)), should be a fraction
of n (it resolves about 1 %: diff takes n over the first image's coverage, e over the
reference's); a wrong probe orientation, camera or material gives tens of percent.

    bench/cycles/run_comparison.py [--samples 64] [--quality balanced] [--cases NAME ...]
        [--mirror] [--noise] [--pemrender build/cli/pemrender] [--blender blender] [--shared ../shared]
        [--work DIR] [--json rows.jsonl]

Needs Blender (Debian 12: `apt-get install blender`, 3.4.1, the reference's version; not
part of scripts/install-deps.sh, it is large and only this benchmark uses it) and the
shared folder with reference/ and assets/. Python 3 standard library only.
"""
import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
# The fields of a case that are a render request; the rest (name, reference) is metadata.
REQUEST_FIELDS = ("scene", "probe", "probe_rotation_deg", "camera", "width", "height",
                  "material_override", "background")


def fail(message):
    sys.exit(f"run_comparison: {message}")


def gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":  # GLB: the JSON chunk follows the 12-byte header
        length = struct.unpack_from("<I", data, 12)[0]
        return json.loads(data[20:20 + length])
    return json.loads(data)


def triangles(path):
    """Triangles of the default scene, every node instance counted (TRIANGLES mode only)."""
    g = gltf_json(path)
    scenes = g.get("scenes", [])
    roots = scenes[g.get("scene", 0)]["nodes"] if scenes else range(len(g.get("nodes", [])))
    total, stack = 0, list(roots)
    while stack:
        node = g["nodes"][stack.pop()]
        stack += node.get("children", [])
        for p in g["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            if p.get("mode", 4) == 4:
                count = p["indices"] if "indices" in p else p["attributes"]["POSITION"]
                total += g["accessors"][count]["count"] // 3
    return total


def timed(cmd, cwd=None, env=None):
    start = time.perf_counter()
    run = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        fail(f"{' '.join(cmd)} exited {run.returncode}:\n{(run.stdout + run.stderr)[-3000:]}")
    return seconds, run.stdout + run.stderr


def error(pemrender, test, reference):
    # diff exits non-zero when its FLIP gate fails; the report is on stdout either way.
    run = subprocess.run([pemrender, "diff", test, reference, "--mask-alpha", "--json"],
                         capture_output=True, text=True)
    try:
        metrics = json.loads(run.stdout)["metrics"]
    except (ValueError, KeyError):
        fail(f"pemrender diff {test} {reference} gave no report:\n{run.stderr[-2000:]}")
    return metrics["rel_rmse"], metrics["hdr_flip"]["mean"]


def cycles(args, case_path, out, seed=None):
    # Debian's Blender embeds the system Python, whose prefix it takes from the first
    # python3.11 on PATH: a pyenv or virtualenv Python first there (maybe the one running
    # this script) would hide Debian's numpy, which the glTF importer needs. Blender's own
    # folder goes first.
    env = dict(os.environ, PATH=os.path.dirname(args.blender) + os.pathsep + os.environ.get("PATH", ""))
    return timed([args.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1",
                  "-P", os.path.join(HERE, "render_case.py"), "--", case_path, out, str(args.samples)]
                 + ([str(seed)] if seed is not None else []), env=env)


def cycles_stages(output):
    # render_case.py's own line: "render_case: times: import 0.46 s, textures 0.00 s, ..."
    for line in output.splitlines():
        if line.startswith("render_case: times: "):
            return {k: float(v.split()[0]) for k, v in
                    (part.split(" ", 1) for part in line[len("render_case: times: "):].split(", "))}
    return {}


def compare(case_path, args, work):
    case = json.load(open(case_path))
    name = case["name"]
    request = os.path.join(work, f"{name}.request.json")
    with open(request, "w") as f:
        json.dump({k: case[k] for k in REQUEST_FIELDS if k in case}, f, indent=1)
    reference = os.path.join(os.path.dirname(case_path), case["reference"]["image"])
    pem_out = os.path.join(work, f"{name}.pemrender.exr")
    cyc_out = os.path.join(work, f"{name}.cycles{args.samples}.exr")
    # The request's paths are relative to the shared folder, so pemrender runs there.
    pem_s, _ = timed([args.pemrender, "render", "--request", request, "--quality", args.quality,
                      "-o", pem_out], cwd=args.shared)
    cyc_s, cyc_log = cycles(args, case_path, cyc_out)
    pem_err, pem_flip = error(args.pemrender, pem_out, reference)
    cyc_err, cyc_flip = error(args.pemrender, cyc_out, reference)
    checked = {}
    if args.noise:
        other = os.path.join(work, f"{name}.cycles{args.samples}.seed1.exr")
        cycles(args, case_path, other, seed=1)
        noise = error(args.pemrender, other, cyc_out)[0] / math.sqrt(2)
        ref_noise = case["reference"]["noise_rel_rms"]
        checked = {"cycles_noise_rel_rms": noise,
                   "cycles_bias": math.sqrt(max(0.0, cyc_err ** 2 - noise ** 2 - ref_noise ** 2))}
    return {
        "case": name, "override": case["material_override"],
        "triangles": triangles(os.path.join(args.shared, case["scene"])),
        "width": case["width"], "height": case["height"],
        "quality": args.quality, "pemrender_s": round(pem_s, 3),
        "pemrender_rel_rmse": pem_err, "pemrender_flip": pem_flip,
        "cycles_samples": args.samples, "cycles_s": round(cyc_s, 3),
        "cycles_rel_rmse": cyc_err, "cycles_flip": cyc_flip, "cycles_stages": cycles_stages(cyc_log),
        "reference_noise_rel_rms": case["reference"]["noise_rel_rms"],
        "ahead_time": "pemrender" if pem_s < cyc_s else "Cycles",
        "ahead_error": "pemrender" if pem_err < cyc_err else "Cycles",
    } | checked


def noise_table(rows, samples):
    lines = [f"| case | Cycles-{samples} relRMSE | its noise (two seeds) | reference noise | bias left |",
             "|" + "---|" * 5]
    for r in rows:
        lines.append(f"| {r['case']} | {100 * r['cycles_rel_rmse']:.2f} % | "
                     f"{100 * r['cycles_noise_rel_rms']:.2f} % | {100 * r['reference_noise_rel_rms']:.2f} % | "
                     f"{100 * r['cycles_bias']:.2f} % |")
    return "\n".join(lines)


def table(rows, samples):
    head = (f"| case | triangles | pemrender s | pemrender relRMSE | Cycles-{samples} s "
            f"| Cycles-{samples} relRMSE | ahead on time | ahead on error |")
    lines = [head, "|" + "---|" * 8]
    for r in rows:
        lines.append(f"| {r['case']} | {r['triangles']:,} | {r['pemrender_s']:.2f} | "
                     f"{100 * r['pemrender_rel_rmse']:.2f} % | {r['cycles_s']:.2f} | "
                     f"{100 * r['cycles_rel_rmse']:.2f} % | {r['ahead_time']} | {r['ahead_error']} |")
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=64, help="Cycles samples per pixel (64)")
    p.add_argument("--quality", default="balanced", help="pemrender preset (balanced)")
    p.add_argument("--cases", nargs="+", metavar="NAME", help="a subset of the cases, by name")
    p.add_argument("--mirror", action="store_true", help="also the mirror case, as its own table")
    p.add_argument("--noise", action="store_true",
                   help="also render Cycles with a second seed: its noise and the bias left")
    p.add_argument("--pemrender", default=os.path.join(REPO, "build", "cli", "pemrender"))
    p.add_argument("--blender", default="blender")
    p.add_argument("--shared", default=os.path.join(os.path.dirname(REPO), "shared"),
                   help="the folder holding reference/ and assets/ (../shared)")
    p.add_argument("--work", help="where requests and images go (default: a new temporary folder)")
    p.add_argument("--json", help="write one JSON line per case here")
    args = p.parse_args()

    blender = shutil.which(args.blender)
    if blender is None:
        fail(f"no Blender at '{args.blender}' (Debian 12: apt-get install blender), or give --blender PATH")
    args.blender = blender
    if not (os.path.isfile(args.pemrender) and os.access(args.pemrender, os.X_OK)):
        fail(f"no pemrender at {args.pemrender}: build it (make) or give --pemrender PATH")
    args.pemrender = os.path.abspath(args.pemrender)
    args.shared = os.path.abspath(args.shared)
    cases_dir = os.path.join(args.shared, "reference", "cases")
    if not os.path.isdir(cases_dir) or not os.path.isdir(os.path.join(args.shared, "assets")):
        fail(f"no shared folder with reference/cases and assets at {args.shared}: give --shared PATH")

    cases = {}
    for f in sorted(os.listdir(cases_dir)):
        if f.endswith(".json"):
            path = os.path.join(cases_dir, f)
            cases[json.load(open(path))["name"]] = path
    wanted = args.cases or sorted(cases)
    unknown = [c for c in wanted if c not in cases]
    if unknown:
        fail(f"no such case: {', '.join(unknown)} (cases: {', '.join(sorted(cases))})")
    override = {c: json.load(open(cases[c]))["material_override"] for c in wanted}
    lambert = [c for c in wanted if override[c] == "lambert"]
    mirror = [c for c in wanted if override[c] == "mirror" and (args.mirror or args.cases)]

    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="pem-cycles-")
    os.makedirs(work, exist_ok=True)
    rows = []
    for c in lambert + mirror:  # one case at a time: never two renderers at once
        print(f"run_comparison: {c}", file=sys.stderr, flush=True)
        rows.append(compare(cases[c], args, work))

    for title, names in (("Lambert", lambert), ("mirror", mirror)):
        part = [r for r in rows if r["case"] in names]
        if part:
            print(f"\n{title} cases, {part[0]['width']}x{part[0]['height']}, pemrender --quality "
                  f"{args.quality}, Cycles {args.samples} spp; images in {work}\n")
            print(table(part, args.samples))
    if args.noise:
        print(f"\nCycles-{args.samples} against the references: its error, its own noise, and the bias left\n")
        print(noise_table(rows, args.samples))
    if args.json:
        with open(args.json, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)


if __name__ == "__main__":
    main()
