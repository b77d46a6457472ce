"""Random request bodies (fixed seed, a bounded count) to every POST
endpoint: each answer is a JSON 4xx or a 202, never a 5xx, and the server
lives on. 15 s of this found the non-UTF-8 message case of test_errors.py."""

import json
import random

from conftest import SAMPLE, Server

PATHS = ["/api/mesh?name=a.obj", "/api/mesh?name=a.ply", "/api/mesh?name=a.glb", "/api/mesh?name=a.stl",
         "/api/mesh?name=a.off", "/api/field", "/api/remesh", "/api/constraints/auto"]


def body(rnd):
    kind = rnd.random()
    if kind < 0.4:
        return bytes(rnd.getrandbits(8) for _ in range(rnd.randint(0, 300)))
    if kind < 0.8:
        return json.dumps({
            "mesh": rnd.choice(["m1", "m2", 3, None]),
            "constraints": rnd.choice([{}, [], "x", {"points": [{"vertex": rnd.randint(-5, 5000),
                                                                  "value": rnd.choice(["min", "max", 0.3, None, "x"])}]},
                                       {"curves": [{"vertices": [1, 2, 3000], "value": 1}]}, {"loops": [[1]]}]),
            "options": rnd.choice([{}, {"spacing": -1}, {"target_vertices": 10}, {"tau": "x"},
                                   {"feature_angle": 1e308}, {"alpha": [1]}, {"conforming": 1}]),
        }).encode()
    return rnd.choice([b"ply\nformat binary_little_endian 1.0\nelement vertex 99999999\nproperty float x\nend_header\n",
                       b"glTF\x02\x00\x00\x00\xff\xff\xff\xff", b"solid x\nfacet normal 0 0 0\n", b"v 1 2 3\nf 1 1 1\n",
                       b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"])


def test_random_bodies_never_get_a_5xx():
    s = Server(SAMPLE)
    try:
        rnd = random.Random(7)
        seen = {}
        for _ in range(1500):
            path = rnd.choice(PATHS)
            status, headers, data = s.request("POST", path, body(rnd), {"Content-Type": "application/json"})
            seen[status] = seen.get(status, 0) + 1
            assert status < 500, (path, status, data[:300])
            if status >= 400:
                assert "error" in json.loads(data)
        assert seen.get(400, 0) > 1000
        assert s.json("GET", "/api/state")["mesh"] is not None
    finally:
        assert s.stop() == 0
