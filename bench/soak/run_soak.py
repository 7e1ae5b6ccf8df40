#!/usr/bin/env python3
"""Soak: `pemrender serve` on a loopback port held at saturation by wrk with a mix of valid
and invalid requests and uploads (bench/soak/soak.lua), while a prober beside it sends the
same kinds one at a time and checks each answer, and resident memory is sampled every
second. Fails on a crash, a socket error, any 5xx but the designed one (a 503 past the
render deadline; 429 for a full queue), a prober answer other than its kind's, a refusal
without a problem detail, resident memory over the limit or still growing after the
warm-up. Prints one JSON line of figures.

    run_soak.py --pemrender build/cli/pemrender [--seconds 600] [--connections 8]
"""
import argparse
import http.client
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))

# What each kind of request may be answered with: the designed refusals of a saturated
# service (429 queue full, 503 past the deadline) are allowed only where a render is asked.
RENDER = {"200", "429", "503 deadline"}
EXPECTED = {
    "render_new_view": RENDER, "render_repeat": RENDER, "render_multipart": RENDER,
    "bad_json": {"400"}, "bad_field": {"400"}, "over_limit": {"413", "422"}, "unknown_scene": {"404"},
    "probe_upload": {"200", "201"}, "probe_truncated": {"400", "422"},
    "scene_upload": {"200", "201"}, "scene_bad": {"400", "422"},
    "metrics": {"200"}, "health": {"200"},
}


def probes(uploads):
    """The prober's requests: (kind, method, path, content type, body)."""
    def render(size, quality, angle):
        return json.dumps({"width": size, "height": size, "quality": quality,
                           "camera": {"position": [5 * math.sin(angle), 1.75, 5 * math.cos(angle)],
                                      "target": [0, 0.5, 0], "yfov_deg": 40}}).encode()
    j = "application/json"
    return [
        ("render_new_view", "POST", "/v1/renders", j, lambda i: render(96, "draft", 2.0 + i * 0.0173)),
        ("render_repeat", "POST", "/v1/renders", j, lambda i: render(96, "draft", 0.0)),
        ("render_multipart", "POST", "/v1/render", uploads["render.multipart.type"].decode(),
         lambda i: uploads["render.multipart"]),
        ("bad_json", "POST", "/v1/renders", j, lambda i: b'{"width": 64, "height": '),
        ("bad_field", "POST", "/v1/renders", j, lambda i: b'{"width": 64, "hieght": 64}'),
        ("over_limit", "POST", "/v1/renders", j, lambda i: b'{"width": 8192, "height": 8192, "lights": 256}'),
        ("unknown_scene", "POST", "/v1/renders", j, lambda i: b'{"scene": "0123456789abcdef", "width": 32, "height": 32}'),
        ("probe_upload", "POST", "/v1/probes", "image/vnd.radiance", lambda i: uploads["probe.hdr"]),
        ("probe_truncated", "POST", "/v1/probes", "image/vnd.radiance", lambda i: uploads["probe-truncated.hdr"]),
        ("scene_upload", "POST", "/v1/scenes", "model/gltf-binary", lambda i: uploads["scene.glb"]),
        ("scene_bad", "POST", "/v1/scenes", "model/gltf-binary", lambda i: uploads["scene-bad.glb"]),
        ("metrics", "GET", "/metrics", None, None),
        ("health", "GET", "/healthz", None, None),
    ]


def probe_once(port, kind, method, path, content_type, body):
    """(answer as EXPECTED names it, seconds, a failure or None)."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    start = time.monotonic()
    try:
        c.request(method, path, body=body, headers={"Content-Type": content_type} if content_type else {})
        r = c.getresponse()
        text = r.read()
        seconds = time.monotonic() - start
        answer = str(r.status)
        failure = None
        if r.status >= 400:
            try:
                detail = json.loads(text).get("detail", "")
            except ValueError:
                detail = ""
            if not detail:
                failure = "%s: %d without a problem detail" % (kind, r.status)
            if r.status == 503 and "deadline" in detail:
                answer = "503 deadline"
        if answer not in EXPECTED[kind]:
            failure = "%s answered %s: %s" % (kind, answer, text[:200])
        return answer, seconds, failure
    except (OSError, http.client.HTTPException) as e:
        return "error", time.monotonic() - start, "%s: the connection failed: %s" % (kind, e)
    finally:
        c.close()


def load_bad_input(name):
    """A module of tests/bad-input: the generator's valid files, the corpus runner's helpers."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(HERE, "..", "..", "tests", "bad-input", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


RUNNER = load_bad_input("run_bad_inputs")


def write_uploads(folder):
    g = load_bad_input("generate")
    probe = g.hdr_rle(64, 32)
    scene = g.glb(g.glb_document())
    files = {
        "probe.hdr": probe,
        "probe-truncated.hdr": probe[: len(probe) // 2],
        "scene.glb": scene,
        "scene-bad.glb": scene[:20] + b"\xff" * 16 + scene[36:],
    }
    body, content_type = RUNNER.multipart([("scene", "scene.glb", scene), ("probe", "probe.hdr", probe),
                                           ("request", "request.json", b'{"width": 48, "height": 48, "quality": "draft"}')])
    files["render.multipart"] = body
    files["render.multipart.type"] = content_type.encode()
    for name, data in files.items():
        with open(os.path.join(folder, name), "wb") as f:
            f.write(data)
    return files


def get(port, path):
    with urllib.request.urlopen("http://127.0.0.1:%d%s" % (port, path), timeout=30) as r:
        return r.status, r.read()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pemrender", required=True)
    p.add_argument("--seconds", type=int, default=600)
    p.add_argument("--connections", type=int, default=8)
    p.add_argument("--max-rss-mib", type=float, default=1024.0,
                   help="resident memory the service may reach (its cache budgets below are 160 MiB)")
    p.add_argument("--max-growth-mib", type=float, default=48.0,
                   help="growth allowed from the warm-up's peak to the last fifth's peak")
    args = p.parse_args()
    if not shutil.which("wrk"):
        sys.exit("wrk is missing (apt-get install wrk)")

    work = tempfile.mkdtemp(prefix="pem-soak-")
    uploads = write_uploads(work)
    port = RUNNER.free_port()
    # Under AddressSanitizer the quarantine of freed blocks is resident memory that is not the
    # service's (256 MiB by default, about twice that with its redzones, still filling during
    # the load); 64 MiB is full before the load starts and still catches a use after free.
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0:quarantine_size_mb=64")
    server = subprocess.Popen(
        [args.pemrender, "serve", "--listen", "127.0.0.1:%d" % port, "--cache-dir", os.path.join(work, "cache"),
         "--queue-length", "8", "--concurrent-renders", "2", "--deadline-ms", "4000",
         "--probe-cache-bytes", "32MiB", "--lighting-cache-bytes", "64MiB", "--scene-cache-bytes", "16MiB",
         "--shadow-cache-bytes", "32MiB", "--result-cache-bytes", "16MiB", "--max-body-bytes", "8MiB"],
        stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "server.log"), "w"), env=env)
    failures = []
    samples = []
    try:
        for _ in range(600):
            try:
                if get(port, "/readyz")[0] == 200:
                    break
            except OSError:
                time.sleep(0.1)
        else:
            sys.exit("the service did not become ready")
        # Warm: the default probe's stacks and scene, so the soak measures the steady state.
        req = urllib.request.Request("http://127.0.0.1:%d/v1/renders" % port, data=b'{"width": 64, "height": 64}',
                                     headers={"Content-Type": "application/json"})
        urllib.request.urlopen(req, timeout=300).read()
        loaded_mib = RUNNER.rss_mib(server.pid)

        stop = threading.Event()

        def sample():
            start = time.monotonic()
            while not stop.wait(1.0):
                if server.poll() is not None:
                    return
                samples.append((time.monotonic() - start, RUNNER.rss_mib(server.pid)))

        probed = {}

        def prober():
            i = 0
            kinds = probes(uploads)
            while not stop.is_set():
                kind, method, path, content_type, body = kinds[i % len(kinds)]
                answer, seconds, failure = probe_once(port, kind, method, path, content_type, body(i) if body else None)
                entry = probed.setdefault(kind, {"answers": {}, "max_ms": 0.0})
                entry["answers"][answer] = entry["answers"].get(answer, 0) + 1
                entry["max_ms"] = round(max(entry["max_ms"], seconds * 1e3), 1)
                if failure and len(failures) < 50:
                    failures.append("prober: " + failure)
                i += 1

        sampler = threading.Thread(target=sample)
        sampler.start()
        probing = threading.Thread(target=prober)
        probing.start()
        wrk = subprocess.run(
            ["wrk", "-t", str(args.connections), "-c", str(args.connections), "-d", "%ds" % args.seconds,
             "--timeout", "120s", "-s", os.path.join(HERE, "soak.lua"), "http://127.0.0.1:%d/" % port],
            env=dict(os.environ, PEM_SOAK_DIR=work, PEM_RUN=str(int(time.time()) % 1000)),
            capture_output=True, text=True)
        stop.set()
        sampler.join()
        probing.join()
        result = None
        for line in wrk.stdout.splitlines():
            if line.startswith("RESULT "):
                result = json.loads(line[len("RESULT "):])
        if result is None:
            sys.exit("wrk gave no result: %s %s" % (wrk.stdout[-2000:], wrk.stderr[-2000:]))

        if server.poll() is not None:
            failures.append("the service died during the soak (exit %s)" % server.returncode)
        errors = {k: v for k, v in result["socket_errors"].items() if v}
        if errors:
            failures.append("socket errors: %s" % errors)
        allowed = set().union(*EXPECTED.values())
        for answer, n in sorted(result["answers"].items()):
            if answer not in allowed:
                failures.append("the load was answered %s %d times" % (answer, n))
        failures += ["a 5xx: " + f for f in result["server_errors"]]
        if server.poll() is None:
            if get(port, "/healthz")[0] != 200:
                failures.append("/healthz failed after the soak")

        warm_end = args.seconds / 5
        warm = [r for t, r in samples if t <= warm_end] or [0.0]
        last = [r for t, r in samples if t >= args.seconds - warm_end] or [0.0]
        peak = max(r for _, r in samples) if samples else 0.0
        if peak > args.max_rss_mib:
            failures.append("resident memory peaked at %.0f MiB, over %.0f MiB" % (peak, args.max_rss_mib))
        if max(last) - max(warm) > args.max_growth_mib:
            failures.append("resident memory grew from %.0f MiB (warm-up peak) to %.0f MiB (last fifth's peak)"
                            % (max(warm), max(last)))
        summary = {
            "seconds": result["seconds"], "connections": args.connections, "requests": result["requests"],
            "rps": result["rps"], "p50_ms": result["p50_ms"], "p90_ms": result["p90_ms"], "p99_ms": result["p99_ms"],
            "max_ms": result["max_ms"], "answers": result["answers"], "prober": probed,
            "rss_mib": {"loaded": round(loaded_mib, 1), "warm_up_peak": round(max(warm), 1), "last_fifth_peak": round(max(last), 1),
                        "peak": round(peak, 1), "samples": len(samples)},
            "failures": failures,
        }
        print(json.dumps(summary, sort_keys=True))
    finally:
        if server.poll() is None:
            server.terminate()
            try:
                code = server.wait(timeout=120)
                if code != 0:
                    failures.append("the service exited %d on SIGTERM" % code)
            except subprocess.TimeoutExpired:
                server.kill()
                failures.append("the service did not stop within 120 s of SIGTERM")
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("soak: " + f, file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
