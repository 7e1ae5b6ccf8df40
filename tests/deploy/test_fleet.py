#!/usr/bin/env python3
"""The fleet test: 3 `pemrender serve` replicas behind nginx running deploy/nginx.conf.

    test_fleet.py PEMRENDER_BINARY [NGINX]

Each probe's PEM stacks must be built on exactly one replica (the owner on nginx's consistent
hash of X-Probe-Id); when the owner of the most probes stops, renders keep succeeding and
each of its probes is rebuilt once, on one other replica; when it comes back (same port and
cache dir) renders still succeed. Loopback only; every process is stopped on failure too.
"""
import json
import os
import random
import re
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fleet  # noqa: E402

PROBES = 6
KEYS = 300
LIGHTING = 'cache="lighting"'


def builds(replicas):
    return [fleet.metric(r.url, "pemrender_cache_builds_total", LIGHTING) if r.proc.poll() is None else None
            for r in replicas]


class Renders:
    """Renders through nginx, each from a new camera so the result cache never answers and
    the lighting cache is asked every time."""

    def __init__(self, url):
        self.url, self.count = url, 0

    def __call__(self, probe):
        self.count += 1
        req = {"probe": probe, "width": 32, "height": 32, "quality": "draft",
               "camera": {"position": [2.5, 1.0 + 0.01 * self.count, 2.5], "target": [0, 0, 0]}}
        status, headers, body = fleet.request("POST", self.url + "/v1/renders", json.dumps(req).encode(),
                                              {"Content-Type": "application/json", "X-Probe-Id": probe}, timeout=120)
        assert status == 200, f"render of {probe}: {status} {body[:300]!r}"
        assert body[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
        return headers


def render_and_attribute(render, replicas, probe):
    """Renders `probe` and returns the index of the replica that built its stacks (None: no build)."""
    before = builds(replicas)
    headers = render(probe)
    after = builds(replicas)
    grown = [i for i, (a, b) in enumerate(zip(before, after)) if a is not None and b != a]
    assert len(grown) <= 1 and all(after[i] - before[i] == 1 for i in grown), \
        f"{probe}: builds went from {before} to {after}"
    assert (headers.get("x-pem-cache") == "miss") == bool(grown), (headers.get("x-pem-cache"), grown)
    return grown[0] if grown else None


def survey(front, keys):
    """The replica (address) nginx sends each key to: GET /v1/probes/{key} of unknown ids (a
    404 from the owner, no work) and the upstream nginx logged for each."""
    log = os.path.join(front.prefix, "access.log")
    start = os.path.getsize(log) if os.path.exists(log) else 0
    for key in keys:
        status = fleet.request("GET", f"{front.url}/v1/probes/{key}")[0]
        assert status == 404, (key, status)
    where = {}

    def logged():
        # nginx writes a log line after the response: the last ones may trail.
        with open(log) as f:
            f.seek(start)
            for line in f.read().splitlines():
                m = re.search(r'key="([^"]*)" upstream="([^"]*)"', line)
                if m and m.group(1) in keys:
                    where[m.group(1)] = m.group(2).split(",")[-1].strip()
        return len(where) == len(keys)
    fleet.wait_until(logged, 10, "every key in nginx's access log")
    return where


def main():
    binary = os.path.abspath(sys.argv[1])
    nginx = sys.argv[2] if len(sys.argv) > 2 else (shutil.which("nginx") or "/usr/sbin/nginx")
    started = time.monotonic()
    tmp = tempfile.mkdtemp(prefix="pem-fleet-")
    # nginx's workers run as another user when the test runs as root; they need to reach
    # their temp folders under the prefix.
    os.chmod(tmp, 0o755)
    ok = False
    try:
        with fleet.Processes() as procs:
            replicas = [fleet.Replica(binary, os.path.join(tmp, f"cache{i}"), os.path.join(tmp, f"replica{i}.log"))
                        for i in range(3)]
            for r in replicas:
                procs.add(r.start())
            front = fleet.Nginx(os.path.join(tmp, "nginx"), [f"127.0.0.1:{r.port}" for r in replicas], nginx)
            checked = front.check()
            assert checked.returncode == 0, "nginx -t rejects deploy/nginx.conf:\n" + checked.stderr
            procs.add(front.start())
            render = Renders(front.url)

            # Uploads name the id the client computed; the service must agree with it.
            probes = []
            for seed in range(PROBES):
                data = fleet.radiance_bytes(64, 32, seed)
                pid = fleet.murmur3_x64_128_hex(data)
                status, _, body = fleet.request("POST", front.url + "/v1/probes", data,
                                                {"Content-Type": "image/vnd.radiance", "X-Probe-Id": pid})
                # 200 as well as 201: the copy to the answering replica may arrive first.
                assert status in (200, 201), f"upload {seed}: {status} {body[:300]!r}"
                assert json.loads(body)["id"] == pid, (json.loads(body)["id"], pid)
                probes.append(pid)
            # The copies reach every replica; an upload builds nothing.
            for r in replicas:
                for pid in probes:
                    fleet.wait_until(lambda: fleet.request("GET", f"{r.url}/v1/probes/{pid}")[0] == 200, 20,
                                     f"probe {pid} on replica {r.port}")
            assert builds(replicas) == [0, 0, 0], builds(replicas)

            # Each probe built once, on one replica; further renders are cache hits anywhere.
            owner = {}
            for pid in probes:
                owner[pid] = render_and_attribute(render, replicas, pid)
                assert owner[pid] is not None, f"{pid}: the first render built nothing"
                for _ in range(2):
                    assert render_and_attribute(render, replicas, pid) is None, f"{pid} was built again"
            counts = builds(replicas)
            assert sum(counts) == PROBES, counts
            for i in range(3):
                assert counts[i] == sum(1 for p in probes if owner[p] == i), (counts, owner)
            keys = ["%032x" % random.getrandbits(128) for _ in range(KEYS)]
            ring = survey(front, keys)
            print(f"owners: {[sum(1 for p in probes if owner[p] == i) for i in range(3)]} probes per replica")

            # The owner of the most probes leaves (SIGTERM: drains and exits 0).
            gone = max(range(3), key=lambda i: sum(1 for p in probes if owner[p] == i))
            moved = [p for p in probes if owner[p] == gone]
            assert replicas[gone].stop() == 0, "SIGTERM should end the replica with 0"
            base = sum(builds(replicas)[i] for i in range(3) if i != gone)
            new_owner = {}
            for pid in probes:
                new_owner[pid] = render_and_attribute(render, replicas, pid)
                assert (new_owner[pid] is not None) == (pid in moved), \
                    f"{pid}: moved={pid in moved} but built on {new_owner[pid]}"
                assert new_owner[pid] != gone
                assert render_and_attribute(render, replicas, pid) is None, f"{pid} was rebuilt twice"
            survivors = sum(b for b in builds(replicas) if b is not None)
            assert survivors - base == len(moved), (survivors, base, moved)
            total = survivors + counts[gone]
            assert total == PROBES + len(moved), total
            # Over many keys: only the keys the stopped replica owned move.
            gone_address = f"127.0.0.1:{replicas[gone].port}"
            after = survey(front, keys)
            moved_keys = [k for k in keys if after[k] != ring[k]]
            assert all(ring[k] == gone_address for k in moved_keys), "a key moved between two running replicas"
            assert all(after[k] != gone_address for k in keys)
            print(f"of {KEYS} keys, {len(moved_keys)} moved ({100 * len(moved_keys) / KEYS:.0f}%), all from the "
                  f"stopped replica; shares before: " +
                  ", ".join(f"{100 * sum(1 for k in keys if ring[k] == a) / KEYS:.0f}%" for a in sorted(set(ring.values()))))
            print(f"replica {gone} stopped: {len(moved)} of {PROBES} probes moved "
                  f"({100 * len(moved) / PROBES:.0f}%), each rebuilt once; builds across the fleet: {total:.0f}")

            # It comes back on the same port with the same cache dir; renders still succeed.
            procs.add(replicas[gone].start())
            for pid in probes:
                render(pid)
            # Past nginx's fail_timeout it owns its probes again; its disk tier still holds
            # their stacks, so it reads them back instead of building.
            time.sleep(11)
            for pid in moved:
                render(pid)
            # Every key is back on its first owner.
            assert survey(front, keys) == ring, "keys did not return to their owner"
            back = fleet.metric(replicas[gone].url, "pemrender_cache_builds_total", LIGHTING)
            disk = fleet.metric(replicas[gone].url, "pemrender_cache_disk_hits_total", LIGHTING)
            requests = fleet.metric(replicas[gone].url, "pemrender_http_requests_total",
                                    'route="POST /v1/renders",status="200"')
            print(f"replica {gone} back: {requests:.0f} renders, {back:.0f} builds, {disk:.0f} disk-tier hits")
            assert requests >= len(moved), "the returned replica got none of its probes' renders back"
            assert back == 0 and disk >= len(moved), (back, disk)
            ok = True
    finally:
        if ok:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"logs kept in {tmp}", file=sys.stderr)
    print(f"fleet test passed in {time.monotonic() - started:.1f}s")


if __name__ == "__main__":
    main()
