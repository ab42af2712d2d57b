#!/usr/bin/env bash
# The BVH export opened by a second, independent parser: Blender's importer (Debian's `blender`,
# not installed by setup.sh: it is large). Imports OUT/poses.bvh and compares the joints with
# OUT/joints.csv (within 5 mm passes). Usage: scripts/check_bvh_blender.sh OUT_DIR
set -euo pipefail
out="${1:?usage: scripts/check_bvh_blender.sh OUT_DIR (a voxcap run folder)}"
if ! command -v blender >/dev/null; then
  echo "blender is not installed (apt-get install --no-install-recommends blender)"; exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
blender -b --python "$here/blender_bvh_check.py" -- "$out/poses.bvh" "$out/joints.csv" 2>&1 | grep "^blender:"
