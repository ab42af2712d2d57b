#!/usr/bin/env bash
# Carving and voxel-class timings (single core) next to the naive carver, measured in one run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build.sh" -DVOXCAP_BUILD_TESTS=ON >/dev/null
build="${VOXCAP_BUILD_DIR:-$root/build}"
taskset -c 0 "$build/bin/bench_carve" 2>/dev/null || "$build/bin/bench_carve"
