#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/<harness>/ (small generated files; run
from anywhere: python3 fuzz/make_corpus.py). Re-running gives the same files.
fuzz/corpus/fuzz_pipeline/slow_repair* are not generated: they are findings of
longer fuzzing (shared/data/fuzz-findings), kept as seeds and replayed by
tests/robustness/fuzz_findings_test.cpp."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3)]
QUAD_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]


def put(harness, name, data):
    d = os.path.join(HERE, "corpus", harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def obj(v, f, extra=""):
    s = "# seed\n" + "".join("v %g %g %g\n" % p for p in v)
    s += "vn 0 0 1\nvt 0 0\n"
    s += "".join("f " + " ".join(str(i + 1) for i in t) + "\n" for t in f)
    return s + extra


def off(v, f):
    s = "OFF\n%d %d 0\n" % (len(v), len(f))
    s += "".join("%g %g %g\n" % p for p in v)
    return s + "".join("%d %s\n" % (len(t), " ".join(map(str, t))) for t in f)


def ply_ascii(v, f):
    s = ("ply\nformat ascii 1.0\ncomment seed\nelement vertex %d\nproperty float x\nproperty float y\n"
         "property float z\nproperty double u\nelement face %d\nproperty list uchar int vertex_indices\n"
         "end_header\n" % (len(v), len(f)))
    s += "".join("%g %g %g 0.5\n" % p for p in v)
    return s + "".join("%d %s\n" % (len(t), " ".join(map(str, t))) for t in f)


def ply_binary(v, f, endian="<", name="little"):
    h = ("ply\nformat binary_%s_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
         "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
         % (name, len(v), len(f))).encode()
    b = b"".join(struct.pack(endian + "3f", *p) for p in v)
    b += b"".join(struct.pack(endian + "B", len(t)) + struct.pack(endian + "%di" % len(t), *t) for t in f)
    return h + b


def stl_ascii(v, f):
    s = "solid seed\n"
    for t in f:
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %g %g %g\n" % v[i] for i in t)
        s += "  endloop\n endfacet\n"
    return s + "endsolid seed\n"


def stl_binary(v, f):
    b = b"seed".ljust(80, b" ") + struct.pack("<I", len(f))
    for t in f:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in t) + b"\0\0"
    return b


def gltf_parts(v, f, face_sizes=None, mode=None, extra_nodes=False):
    """JSON dict and BIN bytes of one mesh: float positions, uint32 indices."""
    pos = b"".join(struct.pack("<3f", *p) for p in v)
    ind = b"".join(struct.pack("<3I", *t) for t in f)
    prim = {"attributes": {"POSITION": 0}, "indices": 1}
    if mode is not None:
        prim["mode"] = mode
    mesh = {"primitives": [prim, {"attributes": {"POSITION": 0}, "mode": 1}]}
    if face_sizes:
        mesh["extras"] = {"hquad_face_sizes": face_sizes}
    nodes = [{"mesh": 0}]
    if extra_nodes:
        nodes = [{"mesh": 0, "children": [1], "matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 0, 0, 1]},
                 {"mesh": 0, "translation": [0, 3, 0], "rotation": [0, 0, 0.7071068, 0.7071068], "scale": [1, -1, 1]}]
    j = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": nodes, "meshes": [mesh],
         "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(v), "type": "VEC3"},
                       {"bufferView": 1, "componentType": 5125, "count": 3 * len(f), "type": "SCALAR"}],
         "bufferViews": [{"buffer": 0, "byteLength": len(pos)},
                         {"buffer": 0, "byteOffset": len(pos), "byteLength": len(ind)}],
         "buffers": [{"byteLength": len(pos) + len(ind)}]}
    return j, pos + ind


def gltf_text(v, f, **kw):
    import base64, json
    j, b = gltf_parts(v, f, **kw)
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(b).decode()
    return json.dumps(j, sort_keys=True)


def glb(v, f, **kw):
    import json
    j, b = gltf_parts(v, f, **kw)
    js = json.dumps(j, sort_keys=True).encode()
    js += b" " * (-len(js) % 4)
    b += b"\0" * (-len(b) % 4)
    body = struct.pack("<I", len(js)) + b"JSON" + js + struct.pack("<I", len(b)) + b"BIN\0" + b
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


put("fuzz_read_obj", "tetra.obj", obj(TETRA_V, TETRA_F))
put("fuzz_read_obj", "quad.obj", obj(QUAD_V, [(0, 1, 2, 3)]))
put("fuzz_read_obj", "slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -3//1 -2//1 -1//1\ng x\ns off\no y\n")
put("fuzz_read_off", "tetra.off", off(TETRA_V, TETRA_F))
put("fuzz_read_off", "quad.off", off(QUAD_V, [(0, 1, 2, 3)]))
put("fuzz_read_ply", "tetra_ascii.ply", ply_ascii(TETRA_V, TETRA_F))
put("fuzz_read_ply", "tetra_le.ply", ply_binary(TETRA_V, TETRA_F))
put("fuzz_read_ply", "tetra_be.ply", ply_binary(TETRA_V, TETRA_F, ">", "big"))
put("fuzz_read_stl", "tetra_ascii.stl", stl_ascii(TETRA_V, TETRA_F))
put("fuzz_read_stl", "tetra_binary.stl", stl_binary(TETRA_V, TETRA_F))
put("fuzz_read_gltf", "tetra.gltf", gltf_text(TETRA_V, TETRA_F))
put("fuzz_read_gltf", "tetra.glb", glb(TETRA_V, TETRA_F))
put("fuzz_read_gltf", "quad_face_sizes.glb", glb(QUAD_V, [(0, 1, 2), (0, 2, 3)], face_sizes=[4]))
put("fuzz_read_gltf", "nodes_strip.glb", glb(QUAD_V, [(0, 1, 3), (2, 0, 1)], mode=5, extra_nodes=True))

put("fuzz_constraints", "points.json", '{"points": [{"vertex": 12, "value": "min"}, {"position": [0.1, 0.2, 0.3], "value": "max"}, {"vertex": 40, "value": 0.7}]}')
put("fuzz_constraints", "curves.json", '{"curves": [{"vertices": [1, 2, 3], "value": 0.25}, {"positions": [[0, 0, 0], [1, 0, 0]], "value": "min"}]}')
put("fuzz_constraints", "loops.json", '{"loops": [{"vertices": [5, 6, 7, 8], "value": 1.0}]}')
put("fuzz_constraints", "empty.json", "{}")

# Pipeline: kind, nx, ny, amplitude, then offsets and edit bytes.
put("fuzz_pipeline", "grid", bytes([0, 3, 3, 0]) + bytes([128] * 60) + bytes([8, 0, 0, 60]))
put("fuzz_pipeline", "cylinder", bytes([1, 5, 2, 20]) + bytes(range(0, 255, 7)) + bytes([8, 1]))
put("fuzz_pipeline", "torus", bytes([2, 5, 3, 10]) + bytes(range(3, 250, 5)) + bytes([8, 0, 1]))
put("fuzz_pipeline", "sphere", bytes([3, 2, 0, 0]) + bytes([128] * 90) + bytes([8, 2, 0, 5, 0, 1, 3, 9]))
put("fuzz_pipeline", "sphere_edits", bytes([3, 3, 0, 50]) + bytes(range(0, 200)) + bytes([10, 4, 4, 7, 3, 1, 2, 9, 2]))
