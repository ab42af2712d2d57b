#!/usr/bin/env bash
# Builds the tracker's arm pose prior, pipelines/arm_poses.csv (track.hierarchical.arm_prior), from
# the true joints of the bench's tune clips only (scripts/bench_split.sh), so that the check half
# stays unseen. Each whole clip is played through `voxcap synth` for its generator's joints.
#
# Usage: scripts/build_arm_prior.sh [OUT]   (default pipelines/arm_poses.csv)
#   EXCLUDE  a clip name (e.g. 12_03) left out: the prior that clip is scored with on the tune half
source "$(dirname "$0")/bench_common.sh"
source "$root/scripts/bench_split.sh"
out="${1:-$root/pipelines/arm_poses.csv}"
if [ ! -d "$shared/data/mocap_more" ]; then
  echo "[build_arm_prior] needs $shared/data/mocap and mocap_more" >&2
  exit 1
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
files=()
for clip in "${TUNE[@]}"; do
  name="$(basename "$clip")"
  [ "$name" = "${EXCLUDE:-}" ] && continue
  "$voxcap" synth --motion "$shared/data/$clip.bvh" --rig tri3 --frames 0 --out "$work/$name" \
    --quiet >/dev/null
  files+=("$work/$name/joints.csv")
done
"$voxcap" arm-prior --joints "${files[@]}" --out "$out"
