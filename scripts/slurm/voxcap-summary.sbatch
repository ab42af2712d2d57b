#!/usr/bin/env bash
# The last step of a voxcap Slurm array: OUT/batch.csv and OUT/batch.html from the takes' folders
# (docs/cluster.md). submit.sh starts it after every array task has ended, however it ended.
#SBATCH --job-name=voxcap-summary
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:15:00
#SBATCH --output=voxcap-summary-%j.log
set -euo pipefail
usage="usage: voxcap-summary.sbatch MANIFEST OUT"
manifest="${1:?$usage}"
out="${2:?$usage}"
voxcap="${VOXCAP:-voxcap}"
# Exit 3 only says that some takes failed; the summary itself was written.
"$voxcap" batch "$manifest" --out "$out" --summary || [ $? -eq 3 ]
