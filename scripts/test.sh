#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest.
# Usage: scripts/test.sh [--sanitize]   (--sanitize: AddressSanitizer + UBSan build in build-asan/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
extra=()
timeout=600
if [ "${1:-}" = "--sanitize" ]; then
  timeout=1200  # the longest tracking tests take about 6 minutes each under ASan
  export VOXCAP_BUILD_DIR="$root/build-asan"
  extra=(-DVOXCAP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo)
fi
build="${VOXCAP_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh" -DVOXCAP_BUILD_TESTS=ON "${extra[@]}"
echo "[test] running ctest in $build"
cd "$build"
ctest --output-on-failure -j 2 --timeout "$timeout"
