#!/usr/bin/python3
"""remesh_numpy.py MESH OUT.png [--target-vertices N] [--conforming]

Remeshes a triangle mesh held as numpy arrays with the hquad Python module
and renders the input and the quad-dominant output side by side to a PNG
with matplotlib (flat shading, edges drawn, faces depth-sorted).

    PYTHONPATH=build/python /usr/bin/python3 examples/remesh_numpy.py \\
        ../shared/data/meshes/fertility.obj fertility.png
"""
import argparse
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

import hquad  # noqa: E402


def face_list(F):
    """Faces as a list of index arrays, from an (m, k) array or a list."""
    return list(F) if isinstance(F, list) else [row for row in np.asarray(F)]


def draw(ax, V, faces, title, edge_width):
    """Flat-shaded orthographic view along -z after a fixed turn, painter's order."""
    a, b = np.radians(-35.0), np.radians(25.0)
    turn = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]]) @ np.array(
        [[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]]
    )
    P = (V - V.mean(axis=0)) @ turn.T
    polys, depth, shade = [], [], []
    light = np.array([0.3, 0.5, 1.0]) / np.linalg.norm([0.3, 0.5, 1.0])
    for f in faces:
        p = P[f]
        n = np.zeros(3)
        for i in range(len(f)):  # Newell normal: right for any polygon
            q, r = p[i], p[(i + 1) % len(f)]
            n += np.cross(q, r)
        if n[2] <= 0:  # facing away
            continue
        polys.append(p[:, :2])
        depth.append(p[:, 2].mean())
        shade.append(0.25 + 0.75 * max(0.0, n @ light / np.linalg.norm(n)))
    order = np.argsort(depth)
    colors = [(0.55 * shade[i], 0.7 * shade[i], 0.95 * shade[i]) for i in order]
    ax.add_collection(
        PolyCollection([polys[i] for i in order], facecolors=colors, edgecolors="k", linewidths=edge_width)
    )
    ax.set_xlim(P[:, 0].min(), P[:, 0].max())
    ax.set_ylim(P[:, 1].min(), P[:, 1].max())
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title, fontsize=10)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    ap.add_argument("mesh")
    ap.add_argument("png")
    ap.add_argument("--target-vertices", type=int, default=3000)
    ap.add_argument("--conforming", action="store_true")
    args = ap.parse_args()

    V, F = hquad.read_mesh(args.mesh)  # numpy arrays, as a libigl or trimesh user holds them
    V = np.asarray(V, dtype=np.float64)
    info = hquad.info(V, F)
    t = time.perf_counter()
    r = hquad.remesh(V, F, target_vertices=args.target_vertices, conforming=args.conforming)
    seconds = time.perf_counter() - t
    sizes = r.report["faces_by_size"]
    quads = sizes.get("4", 0)
    print(
        f"{args.mesh}: {info['vertices']} vertices, genus {info['genus']} -> {len(r.V)} vertices, "
        f"{len(r.faces)} faces ({100.0 * quads / len(r.faces):.1f}% quads) in {seconds:.1f} s"
    )

    fig, axes = plt.subplots(1, 2, figsize=(12, 6), dpi=110)
    draw(axes[0], V, face_list(F), f"input: {info['faces']} triangles", 0.05)
    draw(axes[1], r.V, r.faces, f"hquad.remesh: {len(r.faces)} faces, {quads} quads", 0.2)
    fig.tight_layout()
    fig.savefig(args.png)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
