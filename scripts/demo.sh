#!/usr/bin/env bash
# The built-in demo: installs what is missing, builds, generates a synthetic capture (procedural body,
# built-in `combo` motion, the HumanEva-like he4 rig), runs the default pipeline on it and evaluates
# the result against the generator's ground truth. Needs nothing from ../shared.
# Usage: scripts/demo.sh [OUT_DIR]     (default: demo_out/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/demo_out}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
voxcap="${VOXCAP_BUILD_DIR:-$root/build}/bin/voxcap"
pipeline="$root/pipelines/track.yaml"

echo "[demo] generating the dataset: builtin:combo, procedural body, he4 rig, 300 frames"
"$voxcap" synth --motion builtin:combo --body procedural --rig he4 --noise clean --frames 300 --seed 1 \
  --out "$out/dataset"
echo "[demo] running $pipeline"
"$voxcap" run "$pipeline" --dataset "$out/dataset" --out "$out/run"
if [ -f "$out/run/joints.csv" ]; then
  echo "[demo] evaluating against the ground truth (paper Eq. 7)"
  "$voxcap" eval --truth "$out/dataset/joints.csv" --estimate "$out/run/joints.csv" --out "$out/eval"
  echo "[demo] error plot: $out/eval/error_over_frames.png"
fi
echo "[demo] outputs: dataset $out/dataset, run $out/run (report.html, joints.csv, poses.bvh/.trc/.json, run.json, overlays/, dumps/), eval $out/eval"
echo "[demo] open $out/run/report.html in a browser"
