#!/usr/bin/env bash
# Learns the offsets that follow the pose, pipelines/joint_regressor.csv
# (pose.joint_offsets.regressor, docs/method.md "Offsets that follow the pose"), from the bench's
# tune half only (scripts/bench_split.sh), so that the check half stays unseen: every tune case of
# scripts/bench_wide.sh (80 frames) is tracked with the regressor off, and `voxcap offsets
# --regressor` fits the tracked joints onto the generator's. The joints it moves are those whose
# error the tune half's leave-one-clip-out lowered; the head, wrists and ankles stay with the fixed
# offsets.
#
# Usage: scripts/learn_joint_regressor.sh [OUT]   (default pipelines/joint_regressor.csv)
source "$(dirname "$0")/bench_common.sh"
out="${1:-$root/pipelines/joint_regressor.csv}"
if [ ! -d "$shared/data/mocap_more" ] || [ ! -d "$shared/data/body" ]; then
  echo "[learn_joint_regressor] needs $shared/data/mocap_more and $shared/data/body" >&2
  exit 1
fi
keep="$(mktemp -d)"
trap 'rm -rf "$keep"' EXIT
BENCH_FRAMES=80 BENCH_KEEP="$keep" BENCH_TRACK_ARGS="--pose.joint_offsets.regressor=" \
  "$root/scripts/bench_wide.sh" tune >/dev/null
pairs=()
for d in "$keep"/*/; do
  [ -f "$d/track.csv" ] && pairs+=(--truth "$d/truth.csv" --estimate "$d/track.csv")
done
"$voxcap" offsets "${pairs[@]}" --regressor "$out" \
  --joints neck,pelvis,l_shoulder,r_shoulder,l_elbow,r_elbow,l_hip,r_hip,l_knee,r_knee
