#!/usr/bin/env bash
# Writes the rig presets of `voxcap synth` to calib/rigs/<name>.yaml.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
voxcap="${VOXCAP_BUILD_DIR:-$root/build}/bin/voxcap"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$root/calib/rigs"
for rig in he4 ring8 tri3; do
  "$voxcap" synth --rig "$rig" --frames 1 --out "$tmp/$rig" --quiet >/dev/null
  cp "$tmp/$rig/rig.yaml" "$root/calib/rigs/$rig.yaml"
  echo "wrote calib/rigs/$rig.yaml"
done
