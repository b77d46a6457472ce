#!/usr/bin/env bash
# Submits a sharded `hquad batch` to Slurm: a job array of K tasks
# (remesh-array.sbatch) and a merge job that runs when all of them have
# ended, whatever their exit code, and joins their results into
# OUT_DIR/results.jsonl. Prints the two job ids ("ARRAY_ID MERGE_ID").
#
#   scripts/slurm/submit.sh K OUT_DIR INPUTS... [hquad batch options]
#
# Extra sbatch options go in SBATCH_ARGS (e.g. "--partition=short").
# HQUAD names the program, as an absolute path or on PATH on the nodes.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: submit.sh K OUT_DIR INPUTS... [hquad batch options]" >&2
  exit 1
fi
k=$1
out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
hquad=${HQUAD:-hquad}
mkdir -p "$out"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_ARGS:-} --array=0-$((k - 1)) --export=ALL,HQUAD="$hquad" \
  --output="$out/slurm-%A_%a.log" "$here/remesh-array.sbatch" "$out" "$@")
array=${array%%;*}
# afterany: a task that ends with failures (exit 5) still has results to merge.
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency=afterany:"$array" --job-name=hquad-merge \
  --cpus-per-task=1 --output="$out/slurm-merge-%j.log" --wrap "'$hquad' batch --merge '$out'")
echo "$array ${merge%%;*}"
