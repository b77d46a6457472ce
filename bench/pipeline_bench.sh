#!/usr/bin/env bash
# Whole-pipeline benchmark of `hquad remesh` (issue 18): the process as a user
# runs it, reading, preparation, automatic constraints and writing included,
# on generated bumpy tori (bench/bumpy_torus.py). Each size is run RUNS times
# (default 3) in a fresh process; prints one JSON object per size with the
# medians of wall time and CPU time (user + sys, less sensitive than wall
# time to other jobs on the machine), the largest max RSS, the CPU time per
# input vertex, and every stage's median seconds from the progress lines
# (a stage run more than once, as tracing in a second attempt, is summed).
#
#   bash bench/pipeline_bench.sh [HQUAD] > pipeline.jsonl
#
# HQUAD defaults to build/hquad. SIZES is a list of n:target pairs, n the
# torus resolution (n * n/2 vertices); the default is the three sizes of the
# issue: 265:5000 (34,980 vertices), 518:20000 (134,162) and 1414:20000
# (999,698). The per-vertex curve of docs/PERFORMANCE.md used
# SIZES="448:20000 633:20000 1000:20000 1414:20000 2000:20000" (100k to 2M).
# Meshes are written once into $WORK (a fresh temporary directory unless
# set) and reused. bench/plot_per_vertex.py draws the per-vertex curve.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
hquad="${1:-$root/build/hquad}"
runs="${RUNS:-3}"
sizes="${SIZES:-265:5000 518:20000 1414:20000}"
work="${WORK:-$(mktemp -d)}"
mkdir -p "$work"
[[ -x "$hquad" ]] || { echo "pipeline_bench.sh: $hquad is not an executable" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "pipeline_bench.sh: needs GNU time (apt-get install time)" >&2; exit 1; }

for pair in $sizes; do
  n="${pair%%:*}" target="${pair#*:}"
  mesh="$work/torus_$n.obj"
  [[ -f "$mesh" ]] || /usr/bin/python3 "$root/bench/bumpy_torus.py" "$n" "$mesh"
  for ((k = 0; k < runs; ++k)); do
    /usr/bin/time -f "%e %M %U %S" -o "$work/time_$k.txt" \
      "$hquad" remesh "$mesh" "$work/out.obj" --target-vertices "$target" 2> "$work/progress_$k.txt"
  done
  /usr/bin/python3 - "$work" "$runs" "$n" "$target" "$hquad" <<'PY'
import json, re, statistics, sys
work, runs, n, target, binary = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
walls, cpus, rss, stages, verts = [], [], 0, {}, None
for k in range(runs):
    wall, kib, user, sys_ = open(f"{work}/time_{k}.txt").read().split()[-4:]
    walls.append(float(wall)); cpus.append(float(user) + float(sys_)); rss = max(rss, int(kib))
    run = {}
    for line in open(f"{work}/progress_{k}.txt"):
        # "hquad: <stage>   <seconds> s  <note>"
        m = re.match(r"hquad: (\S[^0-9]*?)\s+([0-9.]+) s\b(.*)", line)
        if not m:
            continue
        stage, secs, note = m.group(1).strip(), float(m.group(2)), m.group(3)
        run[stage] = run.get(stage, 0.0) + secs
        if stage == "read":
            verts = int(re.search(r"(\d+) vertices", note).group(1))
    for s, v in run.items():
        stages.setdefault(s, []).append(v)
cpu = statistics.median(cpus)
print(json.dumps({
    "binary": binary, "torus_n": n, "input_vertices": verts, "target_vertices": target, "runs": runs,
    "wall_s": statistics.median(walls), "cpu_s": cpu, "max_rss_mib": rss // 1024,
    "cpu_us_per_vertex": 1e6 * cpu / verts if verts else None,
    "stages_s": {s: round(statistics.median(v), 4) for s, v in stages.items()},
}))
PY
done
