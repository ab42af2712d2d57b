#!/usr/bin/env bash
# Carving and voxel-class timings (single core) next to the naive carver, measured in one run.
source "$(dirname "$0")/bench_common.sh"
one_core "$build/bin/bench_carve"
