#!/usr/bin/env python3
"""Feeds the malformed-input corpus (generate.py) to the command line and to the service.

    run_bad_inputs.py --pemrender BIN --corpus DIR [--cli-every K] [--skip-service] [--skip-cli]

Command line: probes through `pemrender probe info`, scenes through `pemrender render
--scene`, requests through `pemrender render --request`. A refused input must exit with a
documented code (64, 65, 66, 74) and a `pemrender:` message, an accepted one with 0; no run may
crash (a signal) or pass 60 s. --cli-every K runs every K-th input only.

Service: one `pemrender serve` on a loopback port; probes to POST /v1/probes, scenes to
POST /v1/scenes (a .gltf with its sidecar files as multipart), requests to POST
/v1/renders. A refused input must get a 4xx problem+json with a detail, never a 5xx or a
dropped connection; afterwards /healthz answers, a valid render still renders, and the
service's resident memory is under --max-rss-mib.

Prints one line per failure and a summary; exits 1 when anything failed.
"""
import argparse
import concurrent.futures
import http.client
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid

# Usage or bad request, unsupported or over a limit, missing file, unreadable file (sysexits).
REFUSAL_CODES = {64, 65, 66, 74}


def cli_command(binary, corpus, item, out_png):
    path = os.path.join(corpus, item["file"])
    if item["kind"] == "probe":
        return [binary, "probe", "info", path]
    if item["kind"] == "scene":
        return [binary, "render", "--scene", path, "--size", "16x16", "--quality", "draft", "-o", out_png]
    return [binary, "render", "--request", path, "-o", out_png]


def run_cli(binary, corpus, item, scratch):
    out_png = os.path.join(scratch, uuid.uuid4().hex + ".png")
    env = dict(os.environ, PEM_VALIDATION="1")
    try:
        p = subprocess.run(cli_command(binary, corpus, item, out_png), capture_output=True, text=True, timeout=60,
                           env=env, errors="replace")
    except subprocess.TimeoutExpired:
        return "hung past 60 s"
    if os.path.exists(out_png):
        os.remove(out_png)
    if p.returncode < 0:
        return "killed by signal %d: %s" % (-p.returncode, p.stderr[-300:])
    if "Vulkan validation" in p.stderr:
        return "Vulkan validation message: " + p.stderr[-300:]
    if item["accept"] is True and p.returncode != 0:
        return "refused a valid input (exit %d): %s" % (p.returncode, p.stderr.strip()[-300:])
    if item["accept"] is False and p.returncode == 0:
        return "accepted an input it must refuse"
    if p.returncode != 0:
        if p.returncode not in REFUSAL_CODES:
            return "exit %d is not a refusal code: %s" % (p.returncode, p.stderr.strip()[-300:])
        if "pemrender: " not in p.stderr:
            return "refused without a message"
    return None


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def multipart(parts):
    boundary = "pem" + uuid.uuid4().hex
    body = b""
    for name, filename, data in parts:
        body += ("--%s\r\nContent-Disposition: form-data; name=\"%s\"; filename=\"%s\"\r\n"
                 "Content-Type: application/octet-stream\r\n\r\n" % (boundary, name, filename)).encode()
        body += data + b"\r\n"
    body += ("--%s--\r\n" % boundary).encode()
    return body, "multipart/form-data; boundary=" + boundary


def request_for(corpus, item):
    path = os.path.join(corpus, item["file"])
    with open(path, "rb") as f:
        data = f.read()
    if item["kind"] == "probe":
        return "/v1/probes", data, "application/octet-stream"
    if item["kind"] == "request":
        return "/v1/renders", data, "application/json"
    name = os.path.basename(path)
    if item.get("sidecars") or name.endswith(".gltf"):
        parts = [(name, name, data)]
        for sidecar in item.get("sidecars", []):
            with open(os.path.join(os.path.dirname(path), sidecar), "rb") as f:
                parts.append((sidecar, sidecar, f.read()))
        body, content_type = multipart(parts)
        return "/v1/scenes", body, content_type
    return "/v1/scenes", data, "model/gltf-binary"


def post(port, route, body, content_type):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    try:
        c.request("POST", route, body=body, headers={"Content-Type": content_type})
        r = c.getresponse()
        return r.status, r.getheader("Content-Type") or "", r.read()
    finally:
        c.close()


def rss_mib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def run_service(binary, corpus, items, max_rss_mib):
    failures = []
    port = free_port()
    cache = tempfile.mkdtemp(prefix="pem-bad-input-")
    env = dict(os.environ, PEM_VALIDATION="1", ASAN_OPTIONS="detect_leaks=0")
    server = subprocess.Popen([binary, "serve", "--listen", "127.0.0.1:%d" % port, "--cache-dir", cache],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True, errors="replace")
    try:
        for _ in range(600):
            try:
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
                c.request("GET", "/readyz")
                if c.getresponse().status == 200:
                    break
            except OSError:
                time.sleep(0.1)
        else:
            return ["the service did not become ready"]
        for item in items:
            route, body, content_type = request_for(corpus, item)
            try:
                status, type_, text = post(port, route, body, content_type)
            except (OSError, http.client.HTTPException) as e:
                failures.append("%s: the connection failed: %s" % (item["file"], e))
                if server.poll() is not None:
                    failures.append("the service died (exit %s)" % server.returncode)
                    return failures
                continue
            if status >= 500:
                failures.append("%s: %d %s" % (item["file"], status, text[:300]))
            elif item["accept"] is True and status >= 400:
                failures.append("%s: refused a valid input: %d %s" % (item["file"], status, text[:300]))
            elif item["accept"] is False and status < 400:
                failures.append("%s: accepted an input it must refuse (%d)" % (item["file"], status))
            elif status >= 400:
                problem = json.loads(text) if type_.startswith("application/problem+json") else {}
                if not problem.get("detail"):
                    failures.append("%s: %d without a problem detail" % (item["file"], status))
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        c.request("GET", "/healthz")
        if c.getresponse().status != 200:
            failures.append("/healthz failed after the corpus")
        status, _, _ = post(port, "/v1/renders", json.dumps({"width": 32, "height": 32, "quality": "draft"}).encode(),
                            "application/json")
        if status != 200:
            failures.append("a valid render after the corpus got %d" % status)
        rss = rss_mib(server.pid)
        print("service: %d inputs, resident memory afterwards %.0f MiB (limit %d)" % (len(items), rss, max_rss_mib))
        if rss > max_rss_mib:
            failures.append("resident memory %.0f MiB is over %d MiB" % (rss, max_rss_mib))
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=60)
        except subprocess.TimeoutExpired:
            server.kill()
            failures.append("the service did not stop within 60 s of SIGTERM")
        if "Vulkan validation" in (server.stderr.read() if server.stderr else ""):
            failures.append("the service logged a Vulkan validation message")
        subprocess.run(["rm", "-rf", cache])
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pemrender", required=True)
    parser.add_argument("--corpus", required=True)
    parser.add_argument("--cli-every", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--max-rss-mib", type=int, default=1536)
    parser.add_argument("--skip-cli", action="store_true")
    parser.add_argument("--skip-service", action="store_true")
    args = parser.parse_args()
    with open(os.path.join(args.corpus, "manifest.json")) as f:
        items = json.load(f)
    failures = []
    start = time.time()
    if not args.skip_cli:
        chosen = items[::args.cli_every]
        scratch = tempfile.mkdtemp(prefix="pem-bad-cli-")
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(lambda i: (i, run_cli(args.pemrender, args.corpus, i, scratch)), chosen))
        failures += ["cli %s (%s): %s" % (i["file"], i["fault"], why) for i, why in results if why]
        os.rmdir(scratch)
        print("command line: %d inputs in %.0f s" % (len(chosen), time.time() - start))
    if not args.skip_service:
        failures += ["service " + f for f in run_service(args.pemrender, args.corpus, items, args.max_rss_mib)]
    for f in failures:
        print("FAIL " + f)
    print("%d failures, %.0f s" % (len(failures), time.time() - start))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
