#!/usr/bin/env bash
# Real footage: Pose2Sim's single-person demo (../shared/data/real/pose2sim_balancing, 4 cameras,
# 100 frames, portrait 1080x1920, no empty plate). Imports its Calib.toml (`voxcap rig import`) and
# videos, tracks with pipelines/track_from_images.yaml (the background estimated from the capture)
# and with two baselines in the same run (its undecided pixels left to the other cameras instead
# of the frames' colours; the median of frames), and compares each with
# Pose2Sim's own filtered 3D result over the 15 joints mapped as the data's README says
# (scripts/compare_pose2sim.py). Pose2Sim's result is a peer's estimate, not truth. Writes
# docs/benchmarks-real.md.
# Usage: scripts/bench_real.sh [OUT]   (default: a temporary folder)
source "$(dirname "$0")/bench_common.sh"
data="$shared/data/real/pose2sim_balancing"
if [ ! -d "$data" ]; then
  echo "[bench_real] skipped: $data is absent"
  exit 0
fi
work="${1:-$(mktemp -d)}"
# The capture volume: a 2.3 x 2.2 m floor area around the platform the subject balances on (the
# README puts him near x = -1.4, y = 0), 2.1 m high; the people in the lab's background lie outside.
"$voxcap" rig import --from pose2sim "$data/calibration/Calib_qualisys.toml" --fps 60 \
  --volume "-2.3 -1.2 0 0.0 1.0 2.1" --out "$work/rig.yaml"
videos=()
for c in 1 2 3 4; do videos+=(--video "cam_0$c=$data/videos/cam0$c.mp4"); done
"$voxcap" import video --rig "$work/rig.yaml" "${videos[@]}" --silhouettes none --image-format jpg \
  --out "$work/ds" --quiet
peer="$data/reference/S00_P00_T01_BalancingTrial_0-100_filt_butterworth.trc"
# estimate: the pipeline's way (the undecided pixels decided by each frame's colours); uncoloured:
# the same estimate with its undecided pixels left to the other cameras; median: of frames.
for variant in estimate uncoloured median; do
  echo "[bench_real] background: $variant"
  case "$variant" in
    uncoloured) opts=(--silhouette.extract.background=estimate
                      --silhouette.extract.undecided_colour=false) ;;
    *) opts=(--silhouette.extract.background="$variant") ;;
  esac
  "$voxcap" run "$root/pipelines/track_from_images.yaml" --dataset "$work/ds" --out "$work/$variant" \
    "${opts[@]}" --quiet
  python3 "$root/scripts/compare_pose2sim.py" "$work/$variant/joints.csv" "$peer" \
    --json "$work/$variant/pose2sim.json"
  sed -n 's/.*"fps_end_to_end": \([0-9.]*\).*/fps end to end: \1/p' "$work/$variant/run.json"
done
python3 - "$work" "$root/docs/benchmarks-real.md" "$(date -u +%F)" <<'PY'
import json, re, sys
work, doc, day = sys.argv[1:]
joints = ["head", "neck", "pelvis", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist",
          "r_wrist", "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle", "r_ankle"]
rows = []
for variant in ("estimate", "uncoloured", "median"):
    r = json.load(open(f"{work}/{variant}/pose2sim.json"))
    fps = re.search(r'"fps_end_to_end": ([0-9.]+)', open(f"{work}/{variant}/run.json").read())
    cells = " | ".join("%.0f" % r["per_joint_mm"][j] if r["posed"] else "-" for j in joints)
    mean = "%.1f" % r["mean_mm"] if r["posed"] else "-"
    frame_mm = sorted(r["per_frame_mm"].values())
    median = "%.0f" % frame_mm[len(frame_mm) // 2] if frame_mm else "-"
    under = sum(d < 60 for d in frame_mm)
    rows.append(f"| {variant} | {r['posed']} of {r['frames']} | {under} | {mean} | {median} | "
                f"{cells} | {float(fps.group(1)):.1f} |")
with open(doc, "w") as f:
    f.write(f"""# Real footage: Pose2Sim's balancing demo

Written by `scripts/bench_real.sh` on {day}. `../shared/data/real/pose2sim_balancing`: 4 real
cameras, 100 frames at 60 fps, portrait 1080x1920, no empty plate, other people in the lab behind.
Calibration: its `Calib_qualisys.toml` through `voxcap rig import --from pose2sim`, with a capture
volume of 2.3 x 2.2 x 2.1 m around the platform. `pipelines/track_from_images.yaml` with the
background estimated from the capture (`estimate`, what `auto` picks here: the pixels no frame
shows uncovered decided by each frame's colours), the same estimate with those pixels left to the
other cameras (`uncoloured`, `undecided_colour: false`) and the median of frames (`median`), all
in the same run.

The distances are to Pose2Sim's own Butterworth-filtered 3D result (OpenPose keypoints
triangulated): a peer's estimate, not truth, and its hips and neck are keypoints, not joint
centres. Joint mapping as the data's README: pelvis is the midpoint of its hips. Means over the
frames with a pose, mm (`median frame`: the median over frames of a frame's mean over the 15
joints); `fps`: end to end on this machine, all cores.

| background | frames with a pose | frames under 60 mm | mean | median frame | {" | ".join(joints)} | fps |
|{"---|" * (len(joints) + 6)}
""" + "\n".join(rows) + """

The issue's target is a pose on at least 95 of the 100 frames within 60 mm; see docs/method.md
("A background without a plate") for what stays undecided and why.
""")
print(open(doc).read())
PY
