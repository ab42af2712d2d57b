#!/usr/bin/env bash
# Learns the offsets that follow the pose, pipelines/joint_regressor.csv
# (pose.joint_offsets.regressor, docs/method.md "Offsets that follow the pose"), from the bench's
# tune half only (scripts/bench_split.sh), so that the check half stays unseen: every tune case of
# scripts/bench_wide.sh (80 frames) is tracked with the regressor off, and `voxcap offsets
# --regressor` fits the tracked joints onto the generator's. The joints it moves are those whose
# error the tune half's leave-one-clip-out lowered; the head, wrists and ankles stay with the fixed
# offsets. Prints that leave-one-clip-out table (each clip's cases scored with a regressor learned
# on the other clips), as docs/method.md gives it.
#
# Usage: scripts/learn_joint_regressor.sh [OUT]   (default pipelines/joint_regressor.csv)
#   KEEP  a folder to keep the tracked cases and the per-case scores in (default: a temporary one)
source "$(dirname "$0")/bench_common.sh"
out="${1:-$root/pipelines/joint_regressor.csv}"
regressor_joints=neck,pelvis,l_shoulder,r_shoulder,l_elbow,r_elbow,l_hip,r_hip,l_knee,r_knee
if [ ! -d "$shared/data/mocap_more" ] || [ ! -d "$shared/data/body" ]; then
  echo "[learn_joint_regressor] needs $shared/data/mocap_more and $shared/data/body" >&2
  exit 1
fi
if [ -n "${KEEP:-}" ]; then
  keep="$KEEP"
  mkdir -p "$keep"
else
  keep="$(mktemp -d)"
  trap 'rm -rf "$keep"' EXIT
fi
BENCH_FRAMES=80 BENCH_KEEP="$keep" BENCH_TRACK_ARGS="--pose.joint_offsets.regressor=" \
  "$root/scripts/bench_wide.sh" tune >/dev/null
# Each case labelled by its clip (the folder is ID-CLIP-RIG-MASKS), for --groups.
pairs=()
for d in "$keep"/*/; do
  clip="$(basename "$d" | cut -d- -f2)"
  [ -f "$d/track.csv" ] && pairs+=(--truth "$d/truth.csv" --estimate "$d/track.csv" --groups "$clip")
done
"$voxcap" offsets "${pairs[@]}" --regressor "$out" --joints "$regressor_joints" \
  >"$keep/leave_one_clip_out.txt"
# Per condition, the mean of the case means. A case's condition is its place in bench_wide.sh's
# default BENCH_CONDITIONS.
python3 - "$keep/leave_one_clip_out.txt" <<'PY'
import os, re, sys
conditions = ["he4 clean, MakeHuman", "he4 noisy, MakeHuman", "he4 hard, MakeHuman",
              "ring8 clean, MakeHuman", "tri3 clean, MakeHuman", "he4 clean, procedural body"]
cases = {}
for line in open(sys.argv[1]):
    m = re.match(r"left out \S+: (.*): \d+ frames, ([\d.]+) -> ([\d.]+) mm", line)
    if m:
        case = int(os.path.basename(os.path.dirname(m.group(1))).split("-")[0])
        cases.setdefault(conditions[(case - 1) % len(conditions)], []).append(
            (float(m.group(2)), float(m.group(3))))
print("| condition | cases | fixed offsets | and the regressor from the other clips | better / worse |")
print("|---|---|---|---|---|")
for c in conditions:
    v = cases.get(c, [])
    if v:
        better = sum(a < b - 0.5 for b, a in v)
        worse = sum(a > b + 0.5 for b, a in v)
        print("| %s | %d | %.1f | %.1f | %d / %d |" % (c, len(v), sum(b for b, _ in v) / len(v),
                                                     sum(a for _, a in v) / len(v), better, worse))
PY
