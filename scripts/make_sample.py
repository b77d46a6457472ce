#!/usr/bin/env python3
"""Writes data/sample.obj: a tube around a trefoil knot (genus 1), hquad's own
sample mesh, and data/sample_constraints.json: two loop constraints around
the tube, which give a field with no critical points (paper, Fig. 10)."""
import json
import math
import os

N_ALONG, N_AROUND, R_TUBE = 240, 16, 0.35


def knot(t):
    return (math.sin(t) + 2 * math.sin(2 * t), math.cos(t) - 2 * math.cos(2 * t), -math.sin(3 * t))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
    verts, faces = [], []
    for i in range(N_ALONG):
        t = 2 * math.pi * i / N_ALONG
        p = knot(t)
        tangent = unit(sub(knot(t + 1e-4), knot(t - 1e-4)))
        normal = unit(cross(tangent, (0.0, 0.0, 1.0)))
        binormal = cross(tangent, normal)
        for j in range(N_AROUND):
            a = 2 * math.pi * j / N_AROUND
            verts.append(tuple(p[k] + R_TUBE * (math.cos(a) * normal[k] + math.sin(a) * binormal[k]) for k in range(3)))
    idx = lambda i, j: (i % N_ALONG) * N_AROUND + (j % N_AROUND)
    for i in range(N_ALONG):
        for j in range(N_AROUND):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            faces.append((a, c, b))
            faces.append((a, d, c))
    with open(os.path.join(here, "sample.obj"), "w") as f:
        f.write("# hquad sample mesh: trefoil-knot tube, genus 1, made by scripts/make_sample.py\n")
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    loops = [{"vertices": [idx(i, j) for j in range(N_AROUND)], "value": val}
             for i, val in ((0, 0.0), (N_ALONG // 2, 1.0))]
    with open(os.path.join(here, "sample_constraints.json"), "w") as f:
        json.dump({"loops": loops}, f)
        f.write("\n")


if __name__ == "__main__":
    main()
