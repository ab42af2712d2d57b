#!/usr/bin/env bash
# Speed of the default pipeline on one thread and on N (voxcap run --threads), with the tracker as
# it was before the per-frame seeds and the subject model (detection_seeds=false,
# subject_model=false) as the baseline, all in the same run: end-to-end fps, best of three, the
# three variants alternating so that the machine's drifts hit them alike. Prints a table with the
# ratios to the one-thread default.
# Usage: scripts/bench_threads.sh [N]   (default 2; BENCH_FRAMES default 150)
source "$(dirname "$0")/bench_common.sh"
threads="${1:-2}"
frames="${BENCH_FRAMES:-150}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cases=(builtin:combo builtin:jog)
if [ -d "$shared/data/mocap" ]; then
  cases+=("$shared/data/mocap/cmu_dazfriendly/02_01.bvh" "$shared/data/mocap/cmu_mbfriendly/131_01.bvh")
fi
variants=("1 " "$threads " "1 --track.hierarchical.detection_seeds=false --track.hierarchical.subject_model=false")
names=("default, 1 thread" "default, $threads threads" "no seeds or subject model, 1 thread")
cpus="0"
for ((c = 1; c < threads; ++c)); do cpus+=",$c"; done

fps_of() {  # dataset, variant index: one run's end-to-end fps
  read -r n extra <<<"${variants[$2]}"
  local cores=0
  [ "$n" != 1 ] && cores="$cpus"
  local args=()
  read -r -a args <<<"$extra"
  taskset -c "$cores" "$voxcap" run "$root/pipelines/track.yaml" --dataset "$1" --out "$work/run" \
    --quiet --threads "$n" "${args[@]}" 2>/dev/null | sed -n 's/.* at \([0-9.]*\) fps end to end/\1/p'
}

echo "| motion | ${names[0]} | ${names[1]} | ${names[2]} |"
echo "|---|---|---|---|"
for m in "${cases[@]}"; do
  "$voxcap" synth --motion "$m" --rig he4 --noise clean --frames "$frames" --out "$work/ds" --quiet \
    >/dev/null 2>&1 || continue
  best=(0 0 0)
  for rep in 1 2 3; do
    for v in 0 1 2; do
      f=$(fps_of "$work/ds" "$v")
      best[$v]=$(python3 -c "print(max(${best[$v]}, ${f:-0}))")
    done
  done
  python3 - "$(basename "$m" .bvh)" "${best[@]}" <<'PY'
import sys
name, a, b, c = sys.argv[1], *map(float, sys.argv[2:])
print(f"| {name} | {a:.1f} fps | {b:.1f} fps ({b / a:.2f}x) | {c:.1f} fps ({c / a:.2f}x) |")
PY
  rm -rf "$work/ds"
done
