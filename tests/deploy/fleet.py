"""Helpers for the deployment tests: replicas of `pemrender serve`, nginx from deploy/nginx.conf,
HTTP on loopback, /metrics, and small Radiance probes. Standard library only."""
import http.client
import math
import os
import re
import signal
import socket
import struct
import subprocess
import time
import urllib.parse

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(method, url, body=None, headers=None, timeout=60):
    """(status, headers dict with lowercase names, body bytes); no exception on 4xx/5xx."""
    u = urllib.parse.urlsplit(url)
    conn = http.client.HTTPConnection(u.hostname, u.port, timeout=timeout)
    try:
        conn.request(method, u.path + (("?" + u.query) if u.query else ""), body=body, headers=headers or {})
        res = conn.getresponse()
        return res.status, {k.lower(): v for k, v in res.getheaders()}, res.read()
    finally:
        conn.close()


def metric(base, name, labels=""):
    """One sample of /metrics: `name{labels}` (labels as written, e.g. 'cache="lighting"')."""
    status, _, body = request("GET", base + "/metrics", timeout=10)
    assert status == 200, status
    want = name + ("{" + labels + "}" if labels else "")
    for line in body.decode().splitlines():
        if line.startswith(want + " "):
            return float(line.split()[-1])
    raise AssertionError(f"{want} missing from {base}/metrics")


def radiance_bytes(width, height, seed):
    """A flat (uncompressed) RGBE Radiance file: a smooth sky with a sun placed by `seed`, so
    every seed is a different, valid probe."""
    header = f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n".encode()
    sun_x, sun_y = (seed * 11) % width, 2 + seed % (height // 2)
    px = bytearray()
    for y in range(height):
        for x in range(width):
            sky = 0.2 + 0.6 * (1 - y / height)
            sun = 40.0 if abs(x - sun_x) <= 1 and abs(y - sun_y) <= 1 else 0.0
            r, g, b = sky * 0.6 + sun, sky * 0.8 + sun, sky + sun
            m = max(r, g, b)
            mant, e = math.frexp(m)
            scale = mant * 256.0 / m
            px += struct.pack("BBBB", int(r * scale), int(g * scale), int(b * scale), e + 128)
    return header + bytes(px)


class Processes:
    """Every child started in the block is stopped when it ends, on failure too."""

    def __init__(self):
        self.children = []

    def add(self, proc):
        self.children.append(proc)
        return proc

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for p in self.children:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 15
        for p in self.children:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        return False


def wait_until(check, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if check():
                return
        except OSError:
            pass
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout}s waiting for {what}")


class Replica:
    """One `pemrender serve` on a fixed loopback port with its own cache dir and log."""

    def __init__(self, binary, cache_dir, log_path, port=None):
        self.binary, self.cache_dir, self.log_path = binary, cache_dir, log_path
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = None

    def start(self, timeout=60):
        log = open(self.log_path, "ab")
        self.proc = subprocess.Popen(
            [self.binary, "serve", "--listen", f"127.0.0.1:{self.port}", "--cache-dir", self.cache_dir,
             "--http-threads", "4"],
            stdout=log, stderr=log, stdin=subprocess.DEVNULL)
        log.close()

        def ready():
            if self.proc.poll() is not None:
                raise AssertionError(f"replica on {self.port} exited with {self.proc.returncode}; see {self.log_path}")
            return request("GET", self.url + "/readyz", timeout=5)[0] == 200
        wait_until(ready, timeout, f"replica {self.port} /readyz")
        return self.proc

    def stop(self, timeout=30):
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=timeout)


def expand_template(text, replicas, listen):
    """deploy/nginx.conf's rule: a non-comment line with @REPLICA@ or @N@ once per replica."""
    out = []
    for line in text.splitlines():
        if re.match(r"^[^#]*(@REPLICA@|@N@)", line):
            for i, address in enumerate(replicas):
                out.append(line.replace("@REPLICA@", address).replace("@N@", str(i)))
        else:
            out.append(line.replace("@LISTEN@", listen))
    return "\n".join(out) + "\n"


class Nginx:
    """nginx in the foreground (a child of the test) with its prefix, pid and logs in `prefix`."""

    def __init__(self, prefix, replicas, nginx="nginx"):
        self.prefix, self.nginx = prefix, nginx
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        os.makedirs(prefix, exist_ok=True)
        with open(os.path.join(REPO, "deploy", "nginx.conf")) as f:
            conf = expand_template(f.read(), replicas, f"127.0.0.1:{self.port}")
        self.conf = os.path.join(prefix, "nginx.conf")
        with open(self.conf, "w") as f:
            f.write(conf)
        self.proc = None

    def args(self, *extra):
        # -e: the compiled-in error log (/var/log/nginx) is not touched before the config is read.
        return [self.nginx, "-p", self.prefix + "/", "-c", self.conf, "-e", os.path.join(self.prefix, "error.log"),
                *extra]

    def check(self):
        return subprocess.run(self.args("-t", "-q"), capture_output=True, text=True)

    def start(self, timeout=20):
        log = open(os.path.join(self.prefix, "stderr.log"), "ab")
        self.proc = subprocess.Popen(self.args("-g", "daemon off;"), stdout=log, stderr=log, stdin=subprocess.DEVNULL)
        log.close()

        def up():
            if self.proc.poll() is not None:
                raise AssertionError(f"nginx exited with {self.proc.returncode}; see {self.prefix}/error.log")
            with socket.create_connection(("127.0.0.1", self.port), timeout=1):
                return True
        wait_until(up, timeout, "nginx")
        return self.proc


def murmur3_x64_128_hex(data, seed=0):
    """The service's content id: MurmurHash3_x64_128 of the bytes (seed 0) as 32 hex digits,
    h1 then h2 (renderer/cache/content_hash.hpp). Clients send it as X-Probe-Id on upload."""
    mask = (1 << 64) - 1
    c1, c2 = 0x87C37B91114253D5, 0x4CF5AD432745937F

    def rotl(x, r):
        return ((x << r) | (x >> (64 - r))) & mask

    def fmix(k):
        k ^= k >> 33
        k = (k * 0xFF51AFD7ED558CCD) & mask
        k ^= k >> 33
        k = (k * 0xC4CEB9FE1A85EC53) & mask
        return k ^ (k >> 33)

    h1 = h2 = seed
    n = len(data) // 16
    for i in range(n):
        k1, k2 = struct.unpack_from("<QQ", data, 16 * i)
        k1 = (rotl((k1 * c1) & mask, 31) * c2) & mask
        h1 = ((rotl(h1 ^ k1, 27) + h2) * 5 + 0x52DCE729) & mask
        k2 = (rotl((k2 * c2) & mask, 33) * c1) & mask
        h2 = ((rotl(h2 ^ k2, 31) + h1) * 5 + 0x38495AB5) & mask
    tail = data[16 * n:]
    k1 = int.from_bytes(tail[:8], "little")
    k2 = int.from_bytes(tail[8:16], "little")
    if len(tail) > 8:
        h2 ^= (rotl((k2 * c2) & mask, 33) * c1) & mask
    if len(tail) > 0:
        h1 ^= (rotl((k1 * c1) & mask, 31) * c2) & mask
    h1 ^= len(data)
    h2 ^= len(data)
    h1 = (h1 + h2) & mask
    h2 = (h2 + h1) & mask
    h1, h2 = fmix(h1), fmix(h2)
    h1 = (h1 + h2) & mask
    h2 = (h2 + h1) & mask
    return f"{h1:016x}{h2:016x}"
