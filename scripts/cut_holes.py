#!/usr/bin/env python3
"""Writes a copy of an OBJ triangle mesh with round holes cut into it, to
measure what boundary loops cost (docs/PERFORMANCE.md, "Many boundary loops").

    python3 scripts/cut_holes.py IN.obj OUT.obj HOLES [RADIUS]

Hole centres are vertices spread by farthest-point sampling from vertex 1;
the faces whose centroid lies within RADIUS (a fraction of the bounding-box
diagonal, default 0.015) of a centre are removed. Deterministic."""
import math
import sys


def main():
    src, dst, holes = sys.argv[1], sys.argv[2], int(sys.argv[3])
    radius = float(sys.argv[4]) if len(sys.argv) > 4 else 0.015
    verts, faces = [], []
    with open(src) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                verts.append(tuple(map(float, t[1:4])))
            elif t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:]])
    centres = [0]
    d = [math.dist(verts[0], p) for p in verts]
    while len(centres) < holes:
        c = max(range(len(verts)), key=lambda k: d[k])
        centres.append(c)
        d = [min(d[k], math.dist(verts[c], p)) for k, p in enumerate(verts)]
    lo = [min(p[k] for p in verts) for k in range(3)]
    hi = [max(p[k] for p in verts) for k in range(3)]
    r = radius * math.dist(lo, hi)
    kept = []
    for f in faces:
        m = [sum(verts[i][k] for i in f) / len(f) for k in range(3)]
        if holes == 0 or all(math.dist(m, verts[c]) >= r for c in centres):
            kept.append(f)
    with open(dst, "w") as o:
        for p in verts:
            o.write("v %.9g %.9g %.9g\n" % p)
        for f in kept:
            o.write("f " + " ".join(str(i + 1) for i in f) + "\n")
    print("%d faces removed, %d holes" % (len(faces) - len(kept), holes))


if __name__ == "__main__":
    main()
