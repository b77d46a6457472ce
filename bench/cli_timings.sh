#!/usr/bin/env bash
# The whole-command timings of docs/PERFORMANCE.md: each command run RUNS
# times (default 3) in a fresh process, reading and writing included; prints
# one markdown row per command with the median, fastest and slowest wall time,
# the median CPU time (user + sys; less sensitive than wall time to other jobs
# on the machine) and the largest max RSS (/usr/bin/time). The load average
# before the first run is printed under the table: compare figures only at
# similar loads.
#
#   bash bench/cli_timings.sh [HQUAD] [MESH_DIR] > timings.md
#
# HQUAD defaults to build/hquad, MESH_DIR to ../shared/data/meshes. The
# 1M-vertex bumpy torus is written by bench/bumpy_torus.py into $WORK (a fresh
# temporary directory unless set); SKIP_BIG=1 leaves it out.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
hquad="${1:-$root/build/hquad}"
meshes="${2:-$root/../shared/data/meshes}"
runs="${RUNS:-3}"
work="${WORK:-$(mktemp -d)}"
mkdir -p "$work"
[[ -x "$hquad" ]] || { echo "cli_timings.sh: $hquad is not an executable" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "cli_timings.sh: needs GNU time (apt-get install time)" >&2; exit 1; }

# label | command (IN and OUT spelled out)
cases=(
  "botijo (41,158 vertices), defaults|remesh $meshes/botijo.obj $work/out.obj -q"
  "botijo, field reused (--field)|remesh $meshes/botijo.obj $work/out.obj -q --field $work/botijo_field.ply"
  "nefertiti (35,219 vertices), defaults|remesh $meshes/nefertiti.obj $work/out.obj -q"
)
"$hquad" field "$meshes/botijo.obj" -o "$work/botijo_field.ply" -q
if [[ "${SKIP_BIG:-0}" != 1 ]]; then
  [[ -f "$work/big.obj" ]] || /usr/bin/python3 "$root/bench/bumpy_torus.py" 1414 "$work/big.obj"
  cases+=("1M-vertex bumpy torus (999,698 vertices), defaults|remesh $work/big.obj $work/out.obj -q --target-vertices 20000"
          "1M-vertex bumpy torus, --diameter --alpha 0|remesh $work/big.obj $work/out.obj -q --target-vertices 20000 --diameter --alpha 0")
fi

load="$(cut -d" " -f1-3 /proc/loadavg)"
echo "| command | runs | median wall | fastest – slowest | median CPU | max RSS |"
echo "|---|---:|---:|---:|---:|---:|"
for c in "${cases[@]}"; do
  label="${c%%|*}" args="${c#*|}"
  walls=() cpus=() rss=0
  for ((k = 0; k < runs; ++k)); do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %M %U %S" -o "$work/time.txt" "$hquad" $args >/dev/null
    read -r wall kib user sys < "$work/time.txt"
    walls+=("$wall")
    cpus+=("$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')")
    (( kib > rss )) && rss=$kib
  done
  sorted=($(printf '%s\n' "${walls[@]}" | sort -g))
  median="${sorted[$(( ${#sorted[@]} / 2 ))]}"
  csorted=($(printf '%s\n' "${cpus[@]}" | sort -g))
  cmedian="${csorted[$(( ${#csorted[@]} / 2 ))]}"
  shown="${args//$work\//}"
  shown="${shown//$meshes\//}"
  echo "| ${label}: \`hquad ${shown}\` | $runs | **${median} s** | ${sorted[0]} – ${sorted[-1]} s | ${cmedian} s | $(( rss / 1024 )) MiB |"
done
echo
echo "Load average before the runs: $load ($(nproc) CPUs); $("$hquad" --version 2>/dev/null | head -1)."
