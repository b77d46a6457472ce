#!/usr/bin/env python3
"""Renders a symmetric remesh with its mirror plane: faces on the kept side
in blue, their mirror images in sand, the seam (edges whose ends lie on the
plane exactly) in red and the plane's outline dashed.

    render_symmetry.py OUT.obj AXIS OFFSET -o image.png [--title T] [--yaw DEG] [--pitch DEG]

AXIS is x, y or z (the plane AXIS = OFFSET, as the report's symmetry.planes
give it). Needs numpy and matplotlib."""
import argparse
import math

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def read_obj(path):
    V, F = [], []
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w[0] == "f":
            F.append([int(x.split("/")[0]) - 1 for x in w[1:]])
    return np.array(V), F


def view(yaw, pitch):
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    return np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]]) @ np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])


def render(ax, V, F, axis, offset, R, title):
    centre = V.mean(0)
    P = (V - centre) @ R.T
    light = np.array([0.3, 0.5, 1.0]) / np.linalg.norm([0.3, 0.5, 1.0])
    polys, depth, colours = [], [], []
    for f in F:
        Q = P[f]
        n = np.zeros(3)
        for k in range(len(f)):
            a, b = Q[k], Q[(k + 1) % len(f)]
            n += [(a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1])]
        ln = np.linalg.norm(n)
        if ln == 0 or n[2] <= 0:
            continue
        s = max(0.0, n @ light / ln)
        kept = V[f, axis].mean() >= offset
        colours.append((0.30 + 0.6 * s, 0.42 + 0.5 * s, 0.72 + 0.28 * s) if kept else (0.62 + 0.38 * s, 0.52 + 0.4 * s, 0.30 + 0.3 * s))
        polys.append(Q[:, :2])
        depth.append(Q[:, 2].mean())
    on = V[:, axis] == offset
    edge_colour, width = [(0.1, 0.1, 0.15)] * len(polys), [0.2] * len(polys)
    # Seam edges go into the same depth order as the faces (painter's
    # algorithm), a little in front, so faces nearer the eye hide them.
    bias = 0.004 * (P[:, 2].max() - P[:, 2].min())
    for f in F:
        for k in range(len(f)):
            a, b = f[k], f[(k + 1) % len(f)]
            if on[a] and on[b] and a < b:
                polys.append(P[[a, b], :2])
                depth.append(P[[a, b], 2].mean() + bias)
                colours.append("none")
                edge_colour.append("red")
                width.append(1.6)
    order = np.argsort(depth)
    ax.add_collection(PolyCollection([polys[i] for i in order], facecolors=[colours[i] for i in order],
                                     edgecolors=[edge_colour[i] for i in order],
                                     linewidths=[width[i] for i in order]))
    # The plane's outline: a rectangle in the plane round the mesh's box.
    lo, hi = V.min(0), V.max(0)
    u, w = [k for k in range(3) if k != axis]
    pad = 0.08 * (hi - lo).max()
    corners = []
    for cu, cw in [(lo[u] - pad, lo[w] - pad), (hi[u] + pad, lo[w] - pad), (hi[u] + pad, hi[w] + pad), (lo[u] - pad, hi[w] + pad)]:
        c = np.zeros(3)
        c[axis], c[u], c[w] = offset, cu, cw
        corners.append(((c - centre) @ R.T)[:2])
    corners.append(corners[0])
    corners = np.array(corners)
    ax.plot(corners[:, 0], corners[:, 1], "--", color="red", linewidth=0.9)
    r = max(np.abs(P[:, :2]).max(), np.abs(corners).max()) * 1.03
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title, fontsize=9, loc="left")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("axis", choices=["x", "y", "z"])
    ap.add_argument("offset", type=float)
    ap.add_argument("-o", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--yaw", type=float, default=35)
    ap.add_argument("--pitch", type=float, default=-25)
    a = ap.parse_args()
    V, F = read_obj(a.mesh)
    fig, ax = plt.subplots(figsize=(6, 6), dpi=110)
    render(ax, V, F, "xyz".index(a.axis), a.offset, view(math.radians(a.yaw), math.radians(a.pitch)), a.title)
    fig.tight_layout()
    fig.savefig(a.o)


main()
