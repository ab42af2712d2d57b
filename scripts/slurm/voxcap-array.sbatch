#!/usr/bin/env bash
# One take of a voxcap batch per Slurm array task: task I runs take I of the manifest into
# OUT/takes/<name>/, with --resume so that a requeued task continues where it stopped.
# Submit the whole batch with scripts/slurm/submit.sh (docs/cluster.md), or by hand:
#   n=$(voxcap batch MANIFEST --list | wc -l)
#   sbatch --array=0-$((n - 1)) voxcap-array.sbatch MANIFEST OUT
# Override any #SBATCH line on the sbatch command line (e.g. --mem=8G) or with SBATCH_* variables.
#SBATCH --job-name=voxcap
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=voxcap-%A_%a.log
set -euo pipefail
usage="usage: voxcap-array.sbatch MANIFEST OUT [voxcap batch options]"
manifest="${1:?$usage}"
out="${2:?$usage}"
shift 2
: "${SLURM_ARRAY_TASK_ID:?is not set: submit this script as a job array (sbatch --array=0-N; docs/cluster.md)}"
voxcap="${VOXCAP:-voxcap}"
echo "[voxcap-array] task $SLURM_ARRAY_TASK_ID of ${SLURM_ARRAY_JOB_ID:-?} on $(hostname): $manifest -> $out"
exec "$voxcap" batch "$manifest" --out "$out" --take "$SLURM_ARRAY_TASK_ID" --resume --quiet "$@"
