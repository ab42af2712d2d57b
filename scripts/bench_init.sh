#!/usr/bin/env bash
# Initial-pose error (Eq. 7) of the paper's initialisation alone, on every frame of a few synthetic
# captures (built-in combo; CMU clips and the MakeHuman body when ../shared is present): the frames where it succeeds, and
# how many it refuses (subject not well separated). Target: under 50 mm on clean data.
# Each case also runs with the body fit started from the truth (init.silhouette's `fit_from`) on the
# frames the initialiser accepts: the error the fit alone leaves, the floor under the first figure.
source "$(dirname "$0")/bench_common.sh"
frames="${1:-120}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
motions=("builtin:combo" "builtin:gestures")
[ -d "$shared/data/mocap" ] && motions+=("$shared/data/mocap/cmu_mbfriendly/12_03.bvh" "$shared/data/mocap/cmu_dazfriendly/07_01.bvh")
bodies=(procedural)
[ -f "$shared/data/body/base.obj" ] && bodies+=(makehuman)
for body in "${bodies[@]}"; do
  for m in "${motions[@]}"; do
    "$voxcap" synth --motion "$m" --rig he4 --body "$body" --body-assets "$shared/data/body" --frames "$frames" \
      --out "$work/ds" --quiet >/dev/null
    one_core "$voxcap" run "$root/pipelines/init_only.yaml" --dataset "$work/ds" --out "$work/run" --quiet >/dev/null 2>&1
    echo "$(basename "$m") ($body body): $("$voxcap" eval --truth "$work/ds/joints.csv" --estimate "$work/run/joints.csv")"
    "$voxcap" run "$root/pipelines/init_only.yaml" --dataset "$work/ds" --out "$work/floor" --quiet \
      --init.silhouette.fit_from="$work/ds/joints.csv" >/dev/null 2>&1
    echo "  the body fit started from the truth: $("$voxcap" eval --truth "$work/ds/joints.csv" --estimate "$work/floor/joints.csv")"
    rm -rf "$work/ds" "$work/run" "$work/floor"
  done
done
