#!/usr/bin/env python3
"""Writes the bumpy torus of bench/remesh_bench.cpp (bumpy_torus(n)) as an OBJ:
shapes::torus(n, n / 2, 2.0, 0.7) with every point scaled by
1 + 0.05 sin(3 atan2(y, x)). n = 1414 gives the 999,698-vertex mesh of the
whole-command timings in docs/PERFORMANCE.md.

    python3 bench/bumpy_torus.py 1414 big.obj
"""
import math
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    n, path = int(sys.argv[1]), sys.argv[2]
    n_major, n_minor, R, r = n, n // 2, 2.0, 0.7
    with open(path, "w") as f:
        for i in range(n_major):
            u = 2 * math.pi * i / n_major
            for j in range(n_minor):
                v = 2 * math.pi * j / n_minor
                x, y, z = (R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)
                s = 1.0 + 0.05 * math.sin(3 * math.atan2(y, x))
                f.write("v %.17g %.17g %.17g\n" % (s * x, s * y, s * z))

        def vid(i, j):
            return (i % n_major) * n_minor + (j % n_minor) + 1

        for i in range(n_major):
            for j in range(n_minor):
                f.write("f %d %d %d\n" % (vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)))
                f.write("f %d %d %d\n" % (vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)))


if __name__ == "__main__":
    main()
