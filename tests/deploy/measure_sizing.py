#!/usr/bin/env python3
"""Measures the figures docs/deploy.md sizes deployments from (not a CTest: it takes minutes).

    python3 tests/deploy/measure_sizing.py build/cli/pemrender [probe.hdr]

Memory per cached probe: the growth of pemrender_cache_bytes{cache="lighting"} after one
render of the probe at each preset. Throughput: a sequential loop of renders of the default
scene from distinct camera positions (so the result cache never answers), per wall second
and per CPU second of the service process (= per core).
"""
import json
import math
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fleet  # noqa: E402


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main():
    binary = sys.argv[1]
    probe_file = sys.argv[2] if len(sys.argv) > 2 else "/work/shared/assets/probes/venice.hdr"
    renders = int(os.environ.get("RENDERS", "12"))
    with tempfile.TemporaryDirectory(prefix="pem-sizing-") as tmp, fleet.Processes() as procs:
        replica = fleet.Replica(binary, os.path.join(tmp, "cache"), os.path.join(tmp, "replica.log"))
        procs.add(replica.start())
        base = replica.url
        with open(probe_file, "rb") as f:
            status, _, body = fleet.request("POST", base + "/v1/probes", f.read(),
                                            {"Content-Type": "application/octet-stream"})
        assert status in (200, 201), (status, body)
        probe = json.loads(body)
        print(f"probe {os.path.basename(probe_file)}: {probe['width']}x{probe['height']}")
        before = fleet.metric(base, "pemrender_cache_bytes", 'cache="lighting"')
        for quality in ("draft", "balanced", "high"):
            req = {"probe": probe["id"], "width": 64, "height": 64, "quality": quality}
            status, _, body = fleet.request("POST", base + "/v1/renders", json.dumps(req).encode(),
                                            {"Content-Type": "application/json"}, timeout=600)
            assert status == 200, (status, body[:300])
            after = fleet.metric(base, "pemrender_cache_bytes", 'cache="lighting"')
            print(f"lighting cache per probe at {quality}: {(after - before) / 2**20:.2f} MiB")
            before = after
        print(f"resident: {fleet.metric(base, 'pemrender_process_resident_bytes') / 2**20:.0f} MiB")

        for side in (256, 512):
            def render(i):
                a = 2 * math.pi * i / 97.0
                req = {"width": side, "height": side, "quality": "balanced",
                       "camera": {"position": [3 * math.cos(a), 1.2, 3 * math.sin(a)], "target": [0, 0, 0]}}
                status, _, body = fleet.request("POST", base + "/v1/renders", json.dumps(req).encode(),
                                                {"Content-Type": "application/json"}, timeout=600)
                assert status == 200, (status, body[:300])
            render(1000 + side)  # warm: the default probe's stacks and the scene
            cpu0, t0 = cpu_seconds(replica.proc.pid), time.monotonic()
            for i in range(renders):
                render(side * 10 + i)
            wall, cpu = time.monotonic() - t0, cpu_seconds(replica.proc.pid) - cpu0
            print(f"{side}x{side} balanced: {renders / wall:.2f} renders/s wall, "
                  f"{renders / cpu:.2f} renders per CPU second ({cpu / wall:.2f} cores busy)")


if __name__ == "__main__":
    main()
