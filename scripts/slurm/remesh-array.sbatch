#!/usr/bin/env bash
# One task of a Slurm job array of `hquad batch`: task I of K remeshes the
# jobs I, I+K, I+2K, ... of the sorted job list into OUT_DIR and writes
# OUT_DIR/results.shard-I-of-K.jsonl. Submit it with submit.sh, which also
# queues the merge (docs/SCALE.md):
#
#   sbatch --array=0-$((K-1)) remesh-array.sbatch OUT_DIR INPUTS... [hquad batch options]
#
# Tasks must be numbered 0..K-1. HQUAD names the program (default: hquad on
# PATH). A task exits 5 when some of its jobs failed (the rest are done and
# recorded); rerunning it resumes.
#SBATCH --job-name=hquad-remesh
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=2G
#SBATCH --time=04:00:00
#SBATCH --output=hquad-remesh-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-<K-1> remesh-array.sbatch OUT_DIR INPUTS... [hquad batch options]" >&2
  exit 1
fi
: "${SLURM_ARRAY_TASK_ID:?run this as a Slurm array task (sbatch --array=0-<K-1>)}"
out=$1
shift
count=${SLURM_ARRAY_TASK_COUNT:-$(( ${SLURM_ARRAY_TASK_MAX:-0} + 1 ))}
exec "${HQUAD:-hquad}" batch "$@" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${count}"
