#!/usr/bin/env bash
# Generation speed of `voxcap synth`: 600 frames x 4 cameras (he4), one core. Target: under 30 s.
source "$(dirname "$0")/bench_common.sh"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
bodies=(procedural)
[ -f "$shared/data/body/base.obj" ] && bodies+=(makehuman)
for body in "${bodies[@]}"; do
  for noise in clean noisy; do
    start=$(date +%s.%N)
    one_core "$voxcap" synth --motion builtin:combo --rig he4 --noise "$noise" --body "$body" \
      --body-assets "$shared/data/body" --frames 600 --out "$out/$body-$noise" --quiet >/dev/null
    end=$(date +%s.%N)
    python3 - "$start" "$end" "$noise" "$body" <<'PY'
import sys
s, e, noise, body = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"synth he4 600 frames x 4 cameras, {body} body, {noise}: {e - s:.1f} s ({600 / (e - s):.0f} frames/s; target < 30 s)")
PY
  done
done
