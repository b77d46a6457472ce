#!/usr/bin/env bash
# Measures `hquad batch --jobs N` against its bound: the slowest single
# remesh plus the sum of all single remeshes over N cores (issue 16: within
# 15%). Each single runs as a batch worker does (--threads max(1, cores/N));
# every time is from /usr/bin/time (wall and user+sys CPU), ROUNDS rounds
# (default 3), and the medians are printed with the load average, since a
# busy machine inflates every wall time. Also checks that the batch's
# outputs equal the singles' byte for byte.
#
#   bench/batch_bound.sh [hquad] [mesh folder] [target vertices] [jobs]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
hquad=$(realpath "${1:-$root/build/hquad}")
meshes=${2:-$root/../shared/data/meshes}
target=${3:-5000}
jobs=${4:-$(nproc)}
rounds=${ROUNDS:-3}
threads=$(( $(nproc) / jobs ))
[ "$threads" -ge 1 ] || threads=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for r in $(seq "$rounds"); do
  mkdir -p "$tmp/s$r"
  for m in "$meshes"/*.obj; do
    n=$(basename "$m" .obj)
    /usr/bin/time -f "$n %e %U %S" -a -o "$tmp/singles$r" \
      "$hquad" --threads "$threads" remesh "$m" "$tmp/s$r/$n.obj" --target-vertices "$target" -q
  done
  load0=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S" -o "$tmp/batch$r" \
    "$hquad" batch "$meshes" --out "$tmp/b$r" --jobs "$jobs" --target-vertices "$target" -q
  echo "$load0 $(cut -d' ' -f1 /proc/loadavg)" > "$tmp/load$r"
  for f in "$tmp/s$r"/*.obj; do
    cmp -s "$f" "$tmp/b$r/$(basename "$f")" || { echo "batch_bound: $(basename "$f") differs from its single run" >&2; exit 1; }
  done
done
/usr/bin/python3 - "$tmp" "$rounds" "$jobs" <<'PY'
import statistics, sys
tmp, rounds, jobs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = []
for r in range(1, rounds + 1):
    singles = [l.split() for l in open(f"{tmp}/singles{r}")]
    wall = [float(s[1]) for s in singles]
    cpu = [float(s[2]) + float(s[3]) for s in singles]
    b = open(f"{tmp}/batch{r}").read().split()
    bw, bc = float(b[0]), float(b[1]) + float(b[2])
    bound = max(wall) + sum(wall) / jobs
    load = open(f"{tmp}/load{r}").read().split()
    rows.append((bw, bound, bw / bound, sum(wall), bc, sum(cpu), len(wall) / bw * 3600 / jobs, len(wall) / bc * 3600))
    print(f"round {r}: batch {bw:.2f} s wall (bound {bound:.2f} s: slowest {max(wall):.2f} + sum {sum(wall):.2f} / {jobs}),"
          f" ratio {bw / bound:.2f}; CPU batch {bc:.2f} s vs singles {sum(cpu):.2f} s; load {load[0]} -> {load[1]}")
med = lambda k: statistics.median(x[k] for x in rows)
print(f"median: batch {med(0):.2f} s, bound {med(1):.2f} s, ratio {med(2):.2f}; "
      f"{med(6):.0f} files/hour/core by wall clock, {med(7):.0f} files per CPU-hour")
PY
