#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then examples/ built against that install alone and
# run on a small synthetic dataset: the joints it prints must be the run's joints.csv.
# Usage: tests/install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/examples" -B "$tmp/ex" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/ex" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }
# The example's compile and link lines name the install, never the source or build tree.
if grep -rqs -e "$src/modules" -e "$build/" "$tmp/ex/CMakeFiles/track_dataset.dir/flags.make" \
    "$tmp/ex/CMakeFiles/track_dataset.dir/link.txt"; then
  echo "the example was built against the source or build tree, not the install" >&2
  exit 1
fi
"$tmp/prefix/bin/voxcap" synth --frames 4 --out "$tmp/ds" --quiet >/dev/null
"$tmp/ex/track_dataset" "$src/pipelines/track.yaml" "$tmp/ds" "$tmp/out" >"$tmp/printed.txt" \
  2>/dev/null
python3 - "$tmp/printed.txt" "$tmp/out/joints.csv" <<'PY'
import sys
printed = {}
for line in open(sys.argv[1]):
    words = line.split()
    if not words or words[0] != "frame":
        continue
    frame, rest = int(words[1]), words[2:]
    printed[frame] = {rest[i]: [float(v) for v in rest[i + 1:i + 4]] for i in range(0, len(rest), 4)}
lines = open(sys.argv[2]).read().splitlines()
header = lines[0].split(",")
rows = [dict(zip(header, l.split(","))) for l in lines[1:]]
assert len(printed) == len(rows) == 4, (len(printed), len(rows))
for row in rows:
    joints = printed[int(row["frame"])]
    assert len(joints) == 15, joints.keys()
    for name, xyz in joints.items():
        for axis, v in zip("xyz", xyz):
            # Printed to 3 decimals, written to 6: each rounding is half its last digit.
            assert abs(float(row[f"{name}_{axis}"]) - v) <= 0.0005 + 0.0000005 + 1e-9, \
                (row["frame"], name, axis, row[f"{name}_{axis}"], v)
print("install test: the example built against the install printed the run's joints")
PY
