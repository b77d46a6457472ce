#!/usr/bin/env python3
"""Latency a viewer user feels, measured against a real `hquad serve`:
POST /api/field after adding, moving and deleting one constraint, and a
remesh to 5000 vertices including polling and the transfer of the result.

    python3 bench/serve_latency.py [MESH] [--hquad build/hquad] [--repeat 5]

Prints, per operation, the median and the range of the wall time of the
request as the client sees it, and the server's CPU time (user + system,
from /proc) spent on it: on a loaded machine the CPU time is the steadier
figure. Only loopback traffic, a bounded number of requests."""

import argparse
import http.client
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time
import urllib.parse

REPO = pathlib.Path(__file__).resolve().parents[1]


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Client:
    def __init__(self, url):
        u = urllib.parse.urlparse(url)
        self.conn = http.client.HTTPConnection(u.hostname, u.port, timeout=120)

    def call(self, method, path, body=None):
        headers = {}
        if isinstance(body, dict):
            body = json.dumps(body).encode()
            headers["Content-Type"] = "application/json"
        self.conn.request(method, path, body=body, headers=headers)
        r = self.conn.getresponse()
        data = r.read()
        if r.status >= 400:
            raise RuntimeError(f"{method} {path}: {r.status} {data[:300]!r}")
        return json.loads(data) if r.getheader("Content-Type", "").startswith("application/json") else data


def timed(pid, f):
    c0, t0 = cpu_seconds(pid), time.perf_counter()
    out = f()
    return out, time.perf_counter() - t0, cpu_seconds(pid) - c0


def summary(name, walls, cpus):
    print(f"{name:28s} wall median {statistics.median(walls):6.3f} s  (min {min(walls):.3f}, max {max(walls):.3f});"
          f"  server CPU median {statistics.median(cpus):6.3f} s", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh", nargs="?", default="/work/shared/data/meshes/nefertiti.obj")
    ap.add_argument("--hquad", default=str(REPO / "build" / "hquad"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--target", type=int, default=5000)
    a = ap.parse_args()

    proc = subprocess.Popen([a.hquad, "serve", "--port", "0", "-q"], stdout=subprocess.PIPE, text=True)
    try:
        url = proc.stdout.readline().strip()
        c = Client(url)
        data = pathlib.Path(a.mesh).read_bytes()
        info, wall, cpu = timed(proc.pid, lambda: c.call("POST", "/api/mesh?name=" + pathlib.Path(a.mesh).name, data))
        mid = info["id"]
        nv = info["info"]["vertices"]
        print(f"{pathlib.Path(a.mesh).name}: {nv} vertices; upload and prepare {wall:.3f} s wall, {cpu:.3f} s CPU")
        geometry, wall, _ = timed(proc.pid, lambda: c.call("GET", "/api/mesh/geometry"))
        print(f"geometry: {len(geometry)} bytes in {wall:.3f} s")
        base = c.call("POST", "/api/constraints/auto", {"mesh": mid, "method": "diameter"})
        field = lambda cons: c.call("POST", "/api/field", {"mesh": mid, "constraints": cons})  # noqa: E731
        first, wall, cpu = timed(proc.pid, lambda: field(base))
        print(f"first field (diameter constraints): {wall:.3f} s wall, {cpu:.3f} s CPU; solve {first['solve_seconds']:.3f} s")

        # A user's edits: a maximum added at some vertex, moved along, deleted.
        walls = {"add": [], "move": [], "delete": []}
        cpus = {"add": [], "move": [], "delete": []}
        for k in range(a.repeat):
            v = (nv // 3 + 997 * k) % nv
            added = dict(base, points=base["points"] + [{"vertex": v, "value": "max"}])
            moved = dict(base, points=base["points"] + [{"vertex": (v + 13) % nv, "value": "max"}])
            for name, cons in (("add", added), ("move", moved), ("delete", base)):
                r, wall, cpu = timed(proc.pid, lambda: field(cons))
                c.call("GET", f"/api/field/{r['field']}")  # the page fetches the values too
                walls[name].append(wall)
                cpus[name].append(cpu)
        for name in walls:
            summary(f"field after {name}", walls[name], cpus[name])

        # The remesh: start, poll as the page does, fetch the mesh.
        rw, rc = [], []
        for _ in range(max(1, a.repeat // 2)):
            def remesh():
                job = c.call("POST", "/api/remesh", {"mesh": mid, "constraints": base,
                                                     "options": {"target_vertices": a.target}})["job"]
                while True:
                    s = c.call("GET", f"/api/remesh/{job}")
                    if s["state"] not in ("queued", "running"):
                        break
                    time.sleep(0.02)
                if s["state"] != "done":
                    raise RuntimeError(s)
                return s, c.call("GET", f"/api/remesh/{job}/mesh")
            (s, mesh), wall, cpu = timed(proc.pid, remesh)
            rw.append(wall)
            rc.append(cpu)
        summary(f"remesh to {a.target} + transfer", rw, rc)
        print(f"  output {s['report']['vertices']} vertices, {len(mesh)} bytes; stages "
              + ", ".join(f"{k} {v:.3f}" for k, v in s["report"]["stages"].items()))
    finally:
        proc.terminate()
        proc.wait(30)
    return 0


if __name__ == "__main__":
    sys.exit(main())
