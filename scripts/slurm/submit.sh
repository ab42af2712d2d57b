#!/usr/bin/env bash
# Submits a voxcap batch to Slurm: a job array with one task per take of MANIFEST, then the
# summary step once every task has ended (docs/cluster.md).
# Usage: scripts/slurm/submit.sh MANIFEST OUT [sbatch options for the array, e.g. --mem=8G]
# Environment: VOXCAP (the voxcap binary, default: voxcap on PATH), VOXCAP_MAX_RUNNING (tasks at
# once, default 50), SBATCH_* (any sbatch option, e.g. SBATCH_PARTITION).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
usage="usage: submit.sh MANIFEST OUT [sbatch options]"
manifest="$(realpath "${1:?$usage}")"
out="$(realpath -m "${2:?$usage}")"
shift 2
voxcap="${VOXCAP:-voxcap}"
command -v sbatch >/dev/null || { echo "submit.sh: sbatch not found (is this a Slurm login node?)" >&2; exit 1; }
# Reading the manifest here names any mistake in it before anything is queued.
takes="$("$voxcap" batch "$manifest" --list)"
n="$(printf '%s\n' "$takes" | grep -c .)"
mkdir -p "$out/slurm"
export VOXCAP="$(command -v "$voxcap")"
array="$(sbatch --parsable --array="0-$((n - 1))%${VOXCAP_MAX_RUNNING:-50}" \
  --output="$out/slurm/take-%a.log" "$@" "$here/voxcap-array.sbatch" "$manifest" "$out")"
array="${array%%;*}"
summary="$(sbatch --parsable --dependency="afterany:$array" --output="$out/slurm/summary.log" \
  "$here/voxcap-summary.sbatch" "$manifest" "$out")"
summary="${summary%%;*}"
echo "submitted $n takes: array job $array, summary job $summary (after the array)"
echo "watch:   squeue -j $array,$summary"
echo "results: $out/batch.csv and $out/batch.html once job $summary ends"
