# Shared by the bench scripts: build once, locate the binary and the shared data.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VOXCAP_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh" -DVOXCAP_BUILD_TESTS=ON >/dev/null
voxcap="$build/bin/voxcap"
shared="${VOXCAP_SHARED_DIR:-$root/../shared}"
# One core, as the targets are stated.
one_core() { if command -v taskset >/dev/null; then taskset -c 0 "$@"; else "$@"; fi; }
