#!/usr/bin/env python3
"""Writes the malformed-input corpus: probes (.hdr, .exr), scenes (.glb, .gltf with
sidecar files) and render requests (.json), each broken in one way, with a manifest
saying what each file is and which fault it carries.

    generate.py OUT_DIR

OUT_DIR/manifest.json lists {"file", "kind": probe|scene|request, "fault", "accept"};
"accept" is true for the few inputs that are odd but valid (the renderer must take them,
repaired or as they are), false for those it must refuse with a message, and null for
files with random bytes overwritten, which may go either way but must never crash.
"""
import base64
import json
import math
import os
import shutil
import struct
import sys
import zlib


def rgbe(r, g, b):
    v = max(r, g, b)
    if v < 1e-32:
        return bytes(4)
    m, e = math.frexp(v)
    scale = m * 256.0 / v
    return bytes([int(r * scale), int(g * scale), int(b * scale), e + 128])


def hdr_header(width, height, extra=b""):
    return b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n" + extra + b"\n-Y %d +X %d\n" % (height, width)


def hdr_flat(width, height):
    pixel = rgbe(0.5, 0.6, 0.7)
    return hdr_header(width, height) + pixel * (width * height)


def hdr_rle(width, height):
    """New-style RLE scanlines: each channel one run of `width` equal bytes."""
    out = bytearray(hdr_header(width, height))
    pixel = rgbe(0.4, 0.5, 0.6)
    for _ in range(height):
        out += bytes([2, 2, width >> 8, width & 0xFF])
        for c in range(4):
            left = width
            while left:
                run = min(127, left)
                out += bytes([128 + run, pixel[c]])
                left -= run
    return bytes(out)


def exr_attr(name, type_name, value):
    return name.encode() + b"\0" + type_name.encode() + b"\0" + struct.pack("<i", len(value)) + value


def exr(width, height, pixel=(0.5, 0.6, 0.7), data_window=None, channels=b"BGR", fill=None):
    """An uncompressed scanline OpenEXR of float channels."""
    xmin, ymin, xmax, ymax = data_window or (0, 0, width - 1, height - 1)
    chlist = b"".join(c.encode() if isinstance(c, str) else bytes([c]) + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1)
                      for c in channels) + b"\0"
    header = b"\x76\x2f\x31\x01" + struct.pack("<i", 2)
    header += exr_attr("channels", "chlist", chlist)
    header += exr_attr("compression", "compression", b"\0")
    header += exr_attr("dataWindow", "box2i", struct.pack("<iiii", xmin, ymin, xmax, ymax))
    header += exr_attr("displayWindow", "box2i", struct.pack("<iiii", 0, 0, width - 1, height - 1))
    header += exr_attr("lineOrder", "lineOrder", b"\0")
    header += exr_attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += exr_attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
    header += exr_attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    header += b"\0"
    rows = []
    for y in range(height):
        values = b""
        for c in range(len(channels)):
            v = pixel[len(channels) - 1 - c] if fill is None else fill(c, y)
            values += struct.pack("<f", v) * width
        rows.append(struct.pack("<ii", y, len(values)) + values)
    offset = len(header) + 8 * height
    table = b""
    for row in rows:
        table += struct.pack("<Q", offset)
        offset += len(row)
    return header + table + b"".join(rows)


TRIANGLE_POSITIONS = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
TRIANGLE_INDICES = struct.pack("<3H", 0, 1, 2) + b"\0\0"


def triangle_gltf(uri="data:application/octet-stream;base64," +
                  base64.b64encode(TRIANGLE_POSITIONS + TRIANGLE_INDICES).decode()):
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": 44, "uri": uri}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    }


def glb(document, binary=TRIANGLE_POSITIONS + TRIANGLE_INDICES, version=2, magic=b"glTF"):
    text = (document if isinstance(document, str) else json.dumps(document)).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    if binary is not None:
        binary += b"\0" * (-len(binary) % 4)
        chunks += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return magic + struct.pack("<II", version, 12 + len(chunks)) + chunks


def glb_document(**changes):
    d = triangle_gltf()
    del d["buffers"][0]["uri"]
    for path, value in changes.items():
        target = d
        keys = path.split("__")
        for k in keys[:-1]:
            target = target[int(k)] if k.isdigit() else target[k]
        last = keys[-1]
        if value is DELETE:
            del target[int(last) if last.isdigit() else last]
        else:
            target[int(last) if last.isdigit() else last] = value
    return d


DELETE = object()


class Corpus:
    def __init__(self, out):
        self.out = out
        self.items = []
        os.makedirs(out, exist_ok=True)

    def add(self, name, data, kind, fault, accept=False, sidecars=None):
        folder = os.path.join(self.out, kind + "s")
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, name)
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        entry = {"file": os.path.relpath(path, self.out), "kind": kind, "fault": fault, "accept": accept}
        if sidecars:
            entry["sidecars"] = sorted(sidecars)
            for sidecar, content in sidecars.items():
                with open(os.path.join(folder, sidecar), "wb") as f:
                    f.write(content)
        self.items.append(entry)


def probes(c):
    good_hdr = hdr_rle(64, 32)
    good_exr = exr(16, 8)
    c.add("valid-rle.hdr", good_hdr, "probe", "none: a valid RLE probe", accept=True)
    c.add("valid.exr", good_exr, "probe", "none: a valid uncompressed probe", accept=True)
    for i, cut in enumerate(sorted({0, 1, 5, 10, 20, 40, 52, 60, 70, 100, 200, 400, len(good_hdr) // 2, len(good_hdr) - 1})):
        c.add("truncated-hdr-%02d.hdr" % i, good_hdr[:cut], "probe", "Radiance file cut to %d bytes" % cut)
    for i, cut in enumerate([0, 3, 4, 8, 30, 100, 200, 300, 340, 360, 400, 500, len(good_exr) // 2, len(good_exr) - 4, len(good_exr) - 1]):
        c.add("truncated-exr-%02d.exr" % i, good_exr[:cut], "probe", "OpenEXR file cut to %d bytes" % cut)
    # A misspelt program name after "#?" is read as Radiance anyway (readers check "#?" alone).
    c.add("misspelt-radiance.hdr", b"#?RADIANSE\n" + good_hdr[11:], "probe", "'#?RADIANSE' program name", accept=None)
    for name, magic in [("text", b"hello world\n"), ("png", b"\x89PNG\r\n\x1a\n" + bytes(64)), ("zeros", bytes(256)),
                        ("bad-exr-magic", b"\x76\x2f\x31\x02" + good_exr[4:]),
                        ("jpeg", b"\xff\xd8\xff\xe0" + bytes(100)), ("gzip", zlib.compress(good_hdr))]:
        c.add("wrong-magic-%s.hdr" % name, magic, "probe", "wrong magic: %s" % name)
        c.add("wrong-magic-%s.exr" % name, magic, "probe", "wrong magic: %s" % name)
    for w, h in [(100000, 100000), (200000, 100000), (2**31 - 1, 2**30), (16384 * 2, 16384), (1 << 20, 1 << 19), (0, 0),
                 (64, 0), (0, 32), (3, 1), (64, 64)]:
        c.add("declared-%dx%d.hdr" % (w, h), hdr_header(w, h) + rgbe(1, 1, 1) * 16, "probe",
              "Radiance header declares %d x %d" % (w, h), accept=False)
    for w, h in [(100000, 100000), (200000, 100000), (1 << 20, 1 << 19)]:
        window = (0, 0, w - 1, h - 1)
        c.add("declared-%dx%d.exr" % (w, h), exr(16, 8, data_window=window), "probe",
              "OpenEXR data window declares %d x %d" % (w, h))
    oversized = good_exr[:8] + b"cree\0string\0" + struct.pack("<i", 1767337472) + good_exr[8:]
    c.add("attribute-larger-than-file.exr", oversized, "probe", "OpenEXR header attribute declaring 1.7 GB in a small file")
    long_name = good_exr[:8] + b"x" * 40 + b"\0string\0" + struct.pack("<i", 1660944384) + good_exr[8:]
    c.add("long-name-attribute-larger-than-file.exr", long_name, "probe",
          "OpenEXR attribute with a 40-character name declaring 1.6 GB in a small file")
    subsampled = exr(16, 8).replace(struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) + b"R", struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 2, 2) + b"R", 1)
    c.add("subsampled-channel.exr", subsampled, "probe", "OpenEXR channel sampled every 2 x 2 pixels")
    short_box = exr(16, 8).replace(b"displayWindow\0box2i\0" + struct.pack("<i", 16),
                                   b"displayWindow\0box2i\0" + struct.pack("<i", 10), 1)
    c.add("short-box2i.exr", short_box, "probe", "OpenEXR box2i attribute declared 10 bytes long")
    # The chunk table follows the header: 8 offsets, then 8 rows of 8 + 3 x 16 floats.
    good_rows = exr(16, 8)
    table = len(good_rows) - 8 * (8 + 3 * 16 * 4) - 8 * 8
    for name, offset, fault in [("chunk-offset-before-file.exr", -1, "OpenEXR chunk offset before the file's start"),
                                ("chunk-offset-past-file.exr", 2**62, "OpenEXR chunk offset past the file's end")]:
        c.add(name, good_rows[:table] + struct.pack("<q", offset) + good_rows[table + 8:], "probe", fault)
    c.add("negative-window.exr", exr(16, 8, data_window=(10, 10, 0, 0)), "probe", "OpenEXR data window with max < min")
    c.add("huge-negative-window.exr", exr(16, 8, data_window=(-2**31, -2**31, 2**31 - 1, 2**31 - 1)), "probe",
          "OpenEXR data window spanning the whole int range")
    for name, extra in [("bad-format", b"FORMAT=32-bit_rle_xyze\n"), ("exposure-nan", b"EXPOSURE=nan\n"),
                        ("exposure-zero", b"EXPOSURE=0\n"), ("exposure-huge", b"EXPOSURE=1e300\n"),
                        ("long-line", b"X" * 100000 + b"\n")]:
        data = b"#?RADIANCE\n" + extra + b"FORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n" + rgbe(1, 1, 1) * 2048
        # EXPOSURE lines describe how the pixels were scaled; readers may ignore them.
        c.add("header-%s.hdr" % name, data, "probe", "Radiance header: %s" % name,
              accept=False if name == "bad-format" else None)
    c.add("no-resolution.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n", "probe", "Radiance header without a resolution line")
    c.add("garbled-resolution.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y abc +X 64\n" + bytes(100), "probe",
          "Radiance resolution line that is not numbers")
    # Broken run-length encoding: runs past the scanline, a zero run, a wrong width marker.
    base = bytearray(hdr_header(64, 32))
    for i, line in enumerate([bytes([2, 2, 0, 64]) + bytes([255, 1]) * 8,
                              bytes([2, 2, 0, 64]) + bytes([128, 5]) * 300,
                              bytes([2, 2, 0, 32]) + bytes([128 + 32, 5]) * 4,
                              bytes([2, 2, 0, 64]) + bytes([0, 0]) * 64,
                              bytes([2, 2, 0x80, 64]) + bytes([192, 1]) * 4,
                              bytes([2, 2, 0, 64]) + bytes([64]) + bytes(10)]):
        c.add("broken-rle-%d.hdr" % i, bytes(base) + line * 32, "probe", "broken RLE scanline, pattern %d" % i)
    nan, inf = float("nan"), float("inf")
    # Non-finite texels are refused naming the first (the service's sanitize option would
    # replace them); negative ones are clamped with a note; a black probe is valid but lights nothing.
    for name, value, accept in [("nan", nan, False), ("inf", inf, False), ("negative-inf", -inf, False),
                                ("negative", -1.0, True), ("huge", 3e38, None), ("zero", 0.0, None)]:
        c.add("pixels-%s.exr" % name, exr(16, 8, fill=lambda ch, y, v=value: v), "probe",
              "every pixel %s" % name, accept=accept)
        c.add("one-row-%s.exr" % name, exr(16, 8, fill=lambda ch, y, v=value: v if (ch, y) == (0, 3) else 0.5),
              "probe", "one row's blue channel %s" % name, accept=True if name == "zero" else accept)
    c.add("channels-none.exr", exr(16, 8, channels=b""), "probe", "OpenEXR without channels")
    c.add("channels-y.exr", exr(16, 8, channels=b"Y"), "probe", "a luminance-only OpenEXR", accept=True)
    c.add("not-2-to-1.exr", exr(16, 16), "probe", "a probe that is not twice as wide as high")
    c.add("tiny.exr", exr(2, 1), "probe", "a 2 x 1 probe", accept=True)


def scenes(c):
    good = glb(glb_document())
    c.add("valid.glb", good, "scene", "none: a valid triangle", accept=True)
    c.add("valid.gltf", json.dumps(triangle_gltf()), "scene", "none: a valid triangle with a data URI", accept=True)
    for i, cut in enumerate([0, 1, 4, 11, 12, 16, 20, 40, len(good) // 2, len(good) - 44, len(good) - 20, len(good) - 1]):
        c.add("truncated-%02d.glb" % i, good[:cut], "scene", "GLB cut to %d bytes" % cut)
    c.add("magic.glb", glb(glb_document(), magic=b"gltf"), "scene", "GLB with wrong magic")
    c.add("version-1.glb", glb(glb_document(), version=1), "scene", "GLB version 1")
    c.add("version-3.glb", glb(glb_document(), version=3), "scene", "GLB version 3")
    lying = bytearray(good)
    struct.pack_into("<I", lying, 8, 1 << 30)
    c.add("length-past-file.glb", bytes(lying), "scene", "GLB total length past the file")
    lying = bytearray(good)
    struct.pack_into("<I", lying, 12, 0xFFFFFFF0)
    c.add("json-chunk-past-file.glb", bytes(lying), "scene", "GLB JSON chunk longer than the file")
    lying = bytearray(good)
    lying[16:20] = b"JSOM"
    c.add("first-chunk-not-json.glb", bytes(lying), "scene", "GLB whose first chunk is not JSON")
    c.add("json-not-json.glb", b"glTF" + struct.pack("<II", 2, 28) + struct.pack("<I4s", 8, b"JSON") + b"{{{{{{{{",
          "scene", "GLB JSON chunk that does not parse")
    c.add("missing-bin.glb", glb(glb_document(), binary=None), "scene", "GLB without its BIN chunk")
    c.add("short-bin.glb", glb(glb_document(), binary=TRIANGLE_POSITIONS[:12]), "scene", "GLB BIN chunk shorter than the buffer")
    faults = [
        ("accessor-count-past-view", {"accessors__0__count": 1000}, "accessor reads past its buffer view"),
        ("accessor-offset-past-view", {"accessors__0__byteOffset": 1000}, "accessor offset past its buffer view"),
        ("view-past-buffer", {"bufferViews__0__byteLength": 4000}, "buffer view past its buffer"),
        ("view-offset-past-buffer", {"bufferViews__1__byteOffset": 1 << 30}, "buffer view offset past its buffer"),
        ("buffer-length-huge", {"buffers__0__byteLength": 1 << 40}, "buffer byteLength of 1 TiB"),
        ("index-past-vertices", None, "index values past the vertex count"),
        ("accessor-count-absurd", {"accessors__0__count": 2**31 - 1}, "accessor count of 2^31 - 1"),
        ("accessor-count-negative", {"accessors__0__count": -3}, "negative accessor count"),
        ("accessor-count-float", {"accessors__0__count": 3.5}, "fractional accessor count"),
        ("accessor-type-wrong", {"accessors__0__type": "MAT9"}, "unknown accessor type"),
        ("component-type-wrong", {"accessors__0__componentType": 1234}, "unknown component type"),
        ("positions-as-int", {"accessors__0__componentType": 5125}, "POSITION as unsigned int"),
        ("accessor-missing", {"meshes__0__primitives__0__attributes__POSITION": 7}, "POSITION names a missing accessor"),
        ("indices-missing", {"meshes__0__primitives__0__indices": 9}, "indices name a missing accessor"),
        ("view-missing", {"accessors__0__bufferView": 5}, "accessor names a missing buffer view"),
        ("buffer-missing", {"bufferViews__0__buffer": 3}, "buffer view names a missing buffer"),
        ("mesh-missing", {"nodes__0__mesh": 4}, "node names a missing mesh"),
        ("scene-missing", {"scene": 2}, "default scene that does not exist"),
        ("node-missing", {"scenes__0__nodes": [5]}, "scene names a missing node"),
        ("cycle-self", {"nodes": [{"mesh": 0, "children": [0]}]}, "node that is its own child"),
        ("cycle-two", {"nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]}, "two nodes each the other's child"),
        ("shared-child", {"nodes": [{"mesh": 0, "children": [2]}, {"children": [2]}, {}], "scenes": [{"nodes": [0, 1]}]},
         "a node with two parents"),
        ("matrix-nan", {"nodes__0__matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, "NaN"]}, "matrix with a string"),
        ("matrix-short", {"nodes__0__matrix": [1, 0, 0]}, "matrix of 3 numbers"),
        ("scale-huge", {"nodes__0__scale": [1e300, 1e300, 1e300]}, "scale of 1e300"),
        ("no-meshes", {"meshes": DELETE, "nodes": [{}]}, "a scene with no mesh at all"),
        ("primitive-mode-points", {"meshes__0__primitives__0__mode": 0}, "points instead of triangles"),
        ("primitive-mode-wrong", {"meshes__0__primitives__0__mode": 99}, "unknown primitive mode"),
        ("material-missing", {"meshes__0__primitives__0__material": 3}, "primitive names a missing material"),
        ("texture-missing", {"materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 4}}}],
                             "meshes__0__primitives__0__material": 0}, "material names a missing texture"),
        ("asset-missing", {"asset": DELETE}, "no asset object"),
        ("asset-version-1", {"asset__version": "1.0"}, "asset version 1.0"),
        ("required-extension", {"extensionsRequired": ["KHR_unknown_thing"], "extensionsUsed": ["KHR_unknown_thing"]},
         "an unsupported required extension"),
        ("wrong-type-accessors", {"accessors": "lots"}, "accessors as a string"),
        ("wrong-type-nodes", {"nodes": {"0": {}}}, "nodes as an object"),
        ("huge-number", {}, "an accessor count of 400 digits"),
        ("sparse-past-view", {"accessors__0__sparse": {"count": 1000, "indices": {"bufferView": 1, "componentType": 5123},
                                                        "values": {"bufferView": 0}}}, "sparse accessor past its views"),
    ]
    for name, changes, fault in faults:
        if name == "index-past-vertices":
            document = glb_document()
            binary = TRIANGLE_POSITIONS + struct.pack("<3H", 0, 1, 60000) + b"\0\0"
            c.add(name + ".glb", glb(document, binary=binary), "scene", fault)
            continue
        document = glb_document(**changes)
        text = json.dumps(document)
        if name == "huge-number":
            text = text.replace('"count": 3', '"count": ' + "9" * 400, 1)
        # Odd but valid: an empty scene, points (skipped with a warning). Integer positions
        # are KHR_mesh_quantization's, which is read whether or not the file declares it.
        odd_but_valid = True if name in ("no-meshes", "primitive-mode-points") else (
            None if name == "positions-as-int" else False)
        c.add(name + ".glb", glb(text), "scene", fault, accept=odd_but_valid)
        external = json.loads(json.dumps(document))
        if isinstance(external.get("buffers"), list):
            external["buffers"][0]["uri"] = "triangle.bin"
        external_text = json.dumps(external)
        if name == "huge-number":
            external_text = external_text.replace('"count": 3', '"count": ' + "9" * 400, 1)
        c.add(name + ".gltf", external_text, "scene", fault, accept=odd_but_valid,
              sidecars={"triangle.bin": TRIANGLE_POSITIONS + TRIANGLE_INDICES})
    for name, uri in [("dotdot", "../../../etc/passwd"), ("dotdot-inside", "sub/../../secret.bin"),
                      ("absolute", "/etc/passwd"), ("file-scheme", "file:///etc/passwd"),
                      ("http", "http://127.0.0.1:1/x.bin"), ("https", "https://example.com/x.bin"),
                      ("missing-file", "not-there.bin"), ("bad-data-uri", "data:application/octet-stream;base64,@@@@"),
                      ("data-uri-short", "data:application/octet-stream;base64,AAAA"), ("empty-uri", ""),
                      ("percent-dotdot", "%2e%2e/%2e%2e/etc/passwd"), ("backslash", "..\\..\\etc\\passwd")]:
        document = triangle_gltf(uri)
        c.add("uri-%s.gltf" % name, json.dumps(document), "scene", "buffer URI %s" % uri)
    for name, uri in [("dotdot", "../textures/x.png"), ("absolute", "/etc/hostname"), ("http", "http://127.0.0.1:1/t.png"),
                      ("file-scheme", "file:///etc/hostname")]:
        document = triangle_gltf()
        document["images"] = [{"uri": uri}]
        document["textures"] = [{"source": 0}]
        document["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
        document["meshes"][0]["primitives"][0]["material"] = 0
        c.add("image-uri-%s.gltf" % name, json.dumps(document), "scene", "image URI %s" % uri)
    deep = "[" * 100000 + "]" * 100000
    c.add("deep-nesting.gltf", '{"asset": {"version": "2.0"}, "extras": ' + deep + "}", "scene", "JSON nested 100000 deep")
    c.add("duplicate-keys.gltf", json.dumps(triangle_gltf())[:-1] + ', "nodes": [{"mesh": 5}]}', "scene",
          "JSON with a duplicate key")
    c.add("not-json.gltf", "this is not json", "scene", "a .gltf that is not JSON")
    c.add("json-array.gltf", "[1, 2, 3]", "scene", "a .gltf that is a JSON array")
    c.add("empty.gltf", "", "scene", "an empty .gltf")
    c.add("utf8-bad.gltf", b'{"asset": {"version": "2.0", "generator": "\xff\xfe"}}', "scene", "invalid UTF-8")


def requests(c):
    base = {"width": 16, "height": 16, "quality": "draft"}
    c.add("valid.json", json.dumps(base), "request", "none", accept=True)
    changes = [
        ("width-zero", {"width": 0}), ("width-negative", {"width": -5}), ("width-huge", {"width": 10**9}),
        ("width-float", {"width": 16.5}), ("width-string", {"width": "16"}), ("width-400-digits", None),
        ("height-null", {"height": None}), ("lights-zero", {"lights": 0}), ("lights-absurd", {"lights": 10**7}),
        ("shadow-map-absurd", {"shadow_map_size": 1 << 20}), ("samples-absurd", {"quality": "reference", "samples": 10**9}),
        ("pem-width-absurd", {"pem_width": 1 << 20}), ("quality-unknown", {"quality": "ultra"}),
        ("quality-number", {"quality": 3}), ("camera-string", {"camera": "front"}),
        ("camera-short", {"camera": {"position": [0, 0], "target": [0, 0, 0]}}),
        ("camera-nan", {"camera": {"position": [0, 0, "nan"], "target": [0, 0, 0]}}),
        ("camera-same-points", {"camera": {"position": [1, 1, 1], "target": [1, 1, 1]}}),
        ("camera-fov-zero", {"camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfov_deg": 0}}),
        ("camera-fov-180", {"camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfov_deg": 180}}),
        ("exposure-negative", {"output": {"exposure": -1}}), ("tonemap-unknown", {"output": {"tonemap": "filmic2"}}),
        ("bit-depth-7", {"output": {"bit_depth": 7}}), ("format-gif", {"output": {"format": "gif"}}),
        ("unknown-field", {"widht": 16}), ("visibility-samples-absurd", {"visibility": "ray_traced",
                                                                          "visibility_samples": 10**6}),
        ("glossiness-2", {"glossiness": 2}), ("seed-negative", {"quality": "reference", "seed": -1}), ("rotation-inf", None), ("background-weird", {"background": {"rgb": 5}}),
        ("scene-empty", {"scene": ""}), ("probe-dir", {"probe": "/"}), ("scene-dev-zero", {"scene": "/dev/zero"}),
        ("probe-proc", {"probe": "/proc/self/mem"}),
    ]
    for name, change in changes:
        if change is None:
            text = json.dumps(base)[:-1]
            text += ', "width": ' + "9" * 400 + "}" if name == "width-400-digits" else ', "probe_rotation_deg": 1e999}'
            c.add(name + ".json", text, "request", name.replace("-", " "))
            continue
        request = dict(base)
        request.update(change)
        c.add(name + ".json", json.dumps(request), "request", name.replace("-", " "))
    c.add("deep-nesting.json", '{"x-deep": ' + "[" * 100000 + "]" * 100000 + "}", "request", "JSON nested 100000 deep")
    c.add("duplicate-keys.json", '{"width": 16, "width": 99999999, "height": 16}', "request", "duplicate key width")
    c.add("not-object.json", "[16, 16]", "request", "a JSON array")
    c.add("not-json.json", "{width: 16}", "request", "not JSON")
    c.add("empty.json", "", "request", "empty")
    c.add("nul-bytes.json", b'{"width": 16\0, "height": 16}', "request", "a NUL byte")


def flipped(c, name, data, kind, count, seed):
    """Valid files with a few bytes overwritten: each may or may not still be valid, but
    none may crash or hang the reader."""
    state = seed
    for i in range(count):
        out = bytearray(data)
        for _ in range(1 + i % 4):
            state = (state * 6364136223846793005 + 1442695040888963407) % (1 << 64)
            out[(state >> 33) % len(out)] = (state >> 17) & 0xFF
        c.add("flipped-%s-%02d%s" % (os.path.splitext(name)[0], i, os.path.splitext(name)[1]), bytes(out), kind,
              "%d bytes of a valid file overwritten (seed %d)" % (1 + i % 4, seed), accept=None)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    if os.path.exists(os.path.join(sys.argv[1], "manifest.json")):
        shutil.rmtree(sys.argv[1])  # an earlier corpus: regenerated whole
    c = Corpus(sys.argv[1])
    probes(c)
    scenes(c)
    requests(c)
    flipped(c, "rle.hdr", hdr_rle(64, 32), "probe", 20, 1)
    flipped(c, "flat.exr", exr(16, 8), "probe", 20, 2)
    flipped(c, "triangle.glb", glb(glb_document()), "scene", 20, 3)
    text = json.dumps(triangle_gltf())
    for i, cut in enumerate(range(7, len(text), max(1, len(text) // 12))):
        c.add("truncated-json-%02d.gltf" % i, text[:cut], "scene", "glTF JSON cut to %d characters" % cut)
    with open(os.path.join(sys.argv[1], "manifest.json"), "w") as f:
        json.dump(c.items, f, indent=1)
    print("%d inputs in %s" % (len(c.items), sys.argv[1]))


if __name__ == "__main__":
    main()
