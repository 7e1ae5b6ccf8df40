#!/usr/bin/env python3
"""Seed corpora for the fuzz targets, from the malformed-input generator's valid and odd
inputs and the shared assets' small files.

    make_seeds.py OUT_DIR [SHARED_ASSETS]
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


BOUNDARY = b"pem-fuzz-boundary"


def write_manifest_seeds(out, i, request):
    """A request as one JSON Lines item with an output, and as a two-item JSON list."""
    try:
        item = json.loads(request)
    except (ValueError, UnicodeDecodeError, RecursionError):
        return
    if not isinstance(item, dict):
        return
    lines = json.dumps(dict(item, output="out/%03d.png" % i)) + "\n" + json.dumps(
        dict(item, view="three-quarter", output={"path": "out/%03d.exr" % i, "half": True}))
    listed = json.dumps([dict(item, output="a.png"), dict(item, output="b.png")])
    for suffix, text in (("lines", lines), ("list", listed)):
        with open(os.path.join(out, "fuzz_batch_manifest", "%03d-%s" % (i, suffix)), "w") as f:
            f.write(text)


def multipart(parts):
    """fuzz_multipart's layout: the boundary, a newline, the body."""
    body = b""
    for name, filename, data in parts:
        body += b"--" + BOUNDARY + b"\r\nContent-Disposition: form-data; name=\"" + name.encode() + b"\""
        if filename:
            body += b"; filename=\"" + filename.encode() + b"\""
        body += b"\r\nContent-Type: application/octet-stream\r\n\r\n" + data + b"\r\n"
    return BOUNDARY + b"\n" + body + b"--" + BOUNDARY + b"--\r\n"


def write_multipart_seed(out, i, corpus, item, data):
    """A scene with its sidecars as the parts POST /v1/scenes takes, or a probe part."""
    name = os.path.basename(item["file"])
    if item["kind"] == "scene":
        parts = [("", name, data)]
        for s in item.get("sidecars", []):
            with open(os.path.join(corpus, os.path.dirname(item["file"]), s), "rb") as f:
                parts.append((s, s, f.read()))
    else:
        parts = [("probe", name, data), ("request", "", b'{"width": 16, "height": 16}')]
    with open(os.path.join(out, "fuzz_multipart", "%03d" % i), "wb") as f:
        f.write(multipart(parts))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    assets = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "..", "..", "shared", "assets")
    corpus = tempfile.mkdtemp(prefix="pem-seeds-")
    subprocess.run([sys.executable, os.path.join(HERE, "..", "tests", "bad-input", "generate.py"), corpus], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(corpus, "manifest.json")) as f:
        items = json.load(f)
    targets = {"probe": "fuzz_probe", "scene": "fuzz_gltf", "request": "fuzz_render_request"}
    for t in list(targets.values()) + ["fuzz_batch_manifest", "fuzz_multipart"]:
        os.makedirs(os.path.join(out, t), exist_ok=True)
    for i, item in enumerate(items):
        with open(os.path.join(corpus, item["file"]), "rb") as f:
            data = f.read()
        if item["kind"] == "scene":
            # fuzz_gltf's layout: a flag byte (1: GLB), the document's length, the document, a sidecar.
            sidecar = b""
            for s in item.get("sidecars", []):
                with open(os.path.join(corpus, os.path.dirname(item["file"]), s), "rb") as f:
                    sidecar = f.read()
            if len(data) > 0xFFFF:
                continue
            data = bytes([1 if item["file"].endswith(".glb") else 0]) + struct.pack(">H", len(data)) + data + sidecar
        if item["kind"] == "request":
            write_manifest_seeds(out, i, data)
        elif len(data) < 1 << 16:
            write_multipart_seed(out, i, corpus, item, data)
        with open(os.path.join(out, targets[item["kind"]], "%03d" % i), "wb") as f:
            f.write(data)
    probes = os.path.join(assets, "probes")
    if os.path.isdir(probes):
        for name in sorted(os.listdir(probes)):
            path = os.path.join(probes, name)
            if os.path.getsize(path) < 1 << 20:
                shutil.copy(path, os.path.join(out, "fuzz_probe", "asset-" + name))
    shutil.rmtree(corpus)
    print("seeds in " + out)


if __name__ == "__main__":
    main()
