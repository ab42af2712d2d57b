#!/usr/bin/env bash
# Fuzzes voxcap's readers with clang's libFuzzer (+ AddressSanitizer and UBSan): rig.yaml, BVH,
# joints.csv, the pipeline loader and the batch manifest. Each target runs for SECONDS (default
# 60) from its corpus in
# tests/fuzz/corpus/<reader>/; an input that crashes is copied there as a regression (the Catch2
# test fuzz_regression runs the corpus in CI) and the script exits non-zero.
# Usage: scripts/fuzz.sh [SECONDS] [reader ...]    (readers: rig bvh joints_csv pipeline manifest)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
shift || true
readers=("$@")
[ ${#readers[@]} -eq 0 ] && readers=(rig bvh joints_csv pipeline manifest)
command -v clang++ >/dev/null || { echo "[fuzz] clang++ is needed (apt-get install clang)"; exit 2; }
build="${VOXCAP_FUZZ_BUILD_DIR:-$root/build-fuzz}"
echo "[fuzz] configuring $build (clang, libFuzzer, ASan, UBSan)"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXCAP_FUZZ=ON \
  -DVOXCAP_BUILD_TESTS=ON >"$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
targets=()
for r in "${readers[@]}"; do targets+=("fuzz_$r"); done
cmake --build "$build" -j "${VOXCAP_JOBS:-2}" --target "${targets[@]}"
failed=0
for r in "${readers[@]}"; do
  corpus="$root/tests/fuzz/corpus/$r"
  work="$(mktemp -d)"
  cp "$corpus"/* "$work/"
  # BVH seeds are the shared CMU clips, read in place (never copied into the repository).
  shared="${VOXCAP_SHARED_DIR:-$root/../shared}"
  if [ "$r" = bvh ] && [ -d "$shared/data/mocap" ]; then
    find "$shared/data/mocap" -name '*.bvh' | while read -r f; do head -c 4096 "$f" >"$work/seed-$(basename "$f")"; done
  fi
  echo "[fuzz] $r: ${seconds}s"
  if ! (cd "$work" && UBSAN_OPTIONS=halt_on_error=1 "$build/tests/fuzz_$r" -max_total_time="$seconds" -max_len=4096 \
          -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$work/" "$work" >"$work/log.txt" 2>&1); then
    failed=1
    for crash in "$work"/crash-* "$work"/timeout-* "$work"/oom-*; do
      [ -e "$crash" ] || continue
      cp "$crash" "$corpus/regression-$(basename "$crash")"
      echo "[fuzz] $r: FOUND $(basename "$crash") -> tests/fuzz/corpus/$r/regression-$(basename "$crash")"
    done
    grep -m5 -E "ERROR|SUMMARY|terminate|what\(\)" "$work/log.txt" || tail -20 "$work/log.txt"
  fi
  echo "[fuzz] $r: $(grep -oE 'stat::number_of_executed_units: [0-9]+' "$work/log.txt" | tail -1 || true) $(tail -1 "$work/log.txt")"
  rm -rf "$work"
done
exit $failed
