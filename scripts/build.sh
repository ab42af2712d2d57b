#!/usr/bin/env bash
# Configures and builds voxcap (Release) into build/ (or $VOXCAP_BUILD_DIR) with two jobs.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${VOXCAP_BUILD_DIR:-$root/build}"
jobs="${VOXCAP_JOBS:-2}"
echo "[build] configuring $build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
echo "[build] compiling with $jobs jobs"
cmake --build "$build" -j "$jobs"
echo "[build] done: $build/bin/voxcap"
