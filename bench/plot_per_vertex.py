#!/usr/bin/env python3
"""Plots the CPU time per input vertex of whole `hquad remesh` runs against
the input size, from the JSON lines of bench/pipeline_bench.sh (one line per
size; lines of several binaries are told apart by their "binary" field).
Needs matplotlib (Debian: python3-matplotlib).

    python3 bench/plot_per_vertex.py OUT.png RESULTS.jsonl [LABEL=PATH ...]

LABEL=PATH names the curve of the binary at PATH (default: the path itself).
The shaded band is 1.5 times the lowest cost of each curve, the bound of
issue 18 (cost per vertex within 1.5x from 100k to 2M vertices).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, results = sys.argv[1], sys.argv[2]
    labels = dict(reversed(a.split("=", 1)) for a in sys.argv[3:])
    curves = {}
    for line in open(results):
        if line.strip():
            r = json.loads(line)
            curves.setdefault(r["binary"], []).append((r["input_vertices"], r["cpu_us_per_vertex"]))
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
    for binary, pts in curves.items():
        pts.sort()
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        line, = ax.plot(xs, ys, "o-", label=labels.get(binary, binary))
        ax.fill_between(xs, min(ys), 1.5 * min(ys), color=line.get_color(), alpha=0.12)
    ax.set_xscale("log")
    ax.set_xlabel("input vertices (bumpy torus, output 20,000 vertices)")
    ax.set_ylabel("CPU time per input vertex (µs)")
    ax.set_ylim(bottom=0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("hquad remesh, whole process (user + sys CPU)")
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main()
