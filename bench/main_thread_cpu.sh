#!/usr/bin/env bash
# Paired whole-process runs of two hquad binaries with the CPU time of the
# main thread, the figure for the critical path on a loaded machine: all work
# not handed to another thread runs there, and unlike wall time it does not
# grow with what else the machine runs (issue 18, docs/PERFORMANCE.md).
#
#   bash bench/main_thread_cpu.sh BEFORE AFTER MESH... > paired.jsonl
#
# Runs BEFORE and AFTER alternately, RUNS times (default 5) per mesh, with the
# default remesh options (EXTRA_ARGS adds some), and prints per binary and mesh
# the medians of user and system CPU and wall time (GNU time) and of the main
# thread's and all threads' CPU time (cpu-clock samples at 4 kHz of a second
# run under `perf record`, split by thread with `perf report --sort pid`; the
# main thread is the one with the process's id). Needs perf (Debian:
# linux-perf), a developer tool, not a dependency of hquad.
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 BEFORE AFTER MESH..." >&2; exit 2; }
before="$1" after="$2"
shift 2
runs="${RUNS:-5}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v perf > /dev/null || { echo "main_thread_cpu.sh: needs perf (apt-get install linux-perf)" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "main_thread_cpu.sh: needs GNU time (apt-get install time)" >&2; exit 1; }

# "main_s all_s" of one run.
thread_cpu() {
  perf record -q -F 4000 -e cpu-clock -o "$work/perf.data" "$1" remesh "$2" "$work/out.obj" -q ${EXTRA_ARGS:-} \
    > /dev/null 2>&1
  perf report -i "$work/perf.data" --sort pid --stdio -n 2> /dev/null | grep -v '^#' | grep -v '^$' |
    awk '{ split($3, a, ":"); t = a[1] + 0; n += $2; if (min == "" || t < min) { min = t; m = $2 } }
         END { printf "%.4f %.4f\n", m / 4000, n / 4000 }'
}

for mesh in "$@"; do
  : > "$work/rows.txt"
  for ((k = 0; k < runs; ++k)); do
    for b in "$before" "$after"; do
      /usr/bin/time -f "%U %S %e" -o "$work/time.txt" "$b" remesh "$mesh" "$work/out.obj" -q ${EXTRA_ARGS:-}
      echo "$b $(tail -1 "$work/time.txt") $(thread_cpu "$b" "$mesh") $(cut -d' ' -f1 /proc/loadavg)" >> "$work/rows.txt"
    done
  done
  /usr/bin/python3 - "$work/rows.txt" "$mesh" <<'PY'
import json, statistics, sys
rows, mesh = sys.argv[1], sys.argv[2]
by = {}
for line in open(rows):
    f = line.split()
    by.setdefault(f[0], []).append([float(x) for x in f[1:7]])
for binary, v in by.items():
    c = [statistics.median(col) for col in zip(*v)]
    print(json.dumps({"binary": binary, "mesh": mesh, "runs": len(v), "user_s": c[0], "sys_s": c[1], "wall_s": c[2],
                      "main_thread_cpu_s": c[3], "all_threads_cpu_s": c[4], "load_average": c[5]}))
PY
done
