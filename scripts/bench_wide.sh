#!/usr/bin/env bash
# Generalisation bench: every usable CMU clip of ../shared/data (mocap/ and mocap_more/), each on a
# MakeHuman body of its own (gender, weight, muscle and height drawn per clip) and the procedural
# body, through the he4, ring8 and tri3 rigs, clean, noisy and hard masks. Each case runs the default
# pipeline (pipelines/track.yaml) and the baseline (pipelines/init_only.yaml: the paper's Sec. 3
# initialisation on every frame). Writes docs/benchmarks-wide.md, the two halves side by side.
#
# The clips are split once, by clip, into a TUNE half and a CHECK half. Thresholds, options
# and designs are chosen on the tune half; the check half is looked at only to report. The eight
# clips of mocap/ were tuned on before the split existed, so all of them are in the tune half. The
# split is in scripts/bench_split.sh; the tracker's arm prior (pipelines/arm_poses.csv) is learned
# from the tune half, so its figures there are in-sample.
#
# Usage: scripts/bench_wide.sh [tune|check|all]   (default all; only `all` writes the doc)
#   BENCH_FRAMES  frames per case at 60 fps (default 150)
#   BENCH_JOBS    cases run at once (default 2). Accuracy only: speed is scripts/bench.sh's.
#   BENCH_TRACK_ARGS  more arguments for the default pipeline's runs (e.g. an option to try:
#                 --init.silhouette.start=paper); the doc is then benchmarks-wide-$BENCH_LABEL.md
#   BENCH_LABEL   that doc's name (default variant)
#   BENCH_KEEP    a folder that keeps each case's true and tracked joints.csv (for
#                 voxcap offsets; scripts/learn_joint_regressor.sh)
#   BENCH_CONDITIONS  the cases per clip, RIG:MASKS:BODY with BODY mh or proc (default: he4 with
#                 clean, noisy and hard masks on the MakeHuman body, ring8 and tri3 clean, and he4
#                 clean on the procedural body)
source "$(dirname "$0")/bench_common.sh"
half="${1:-all}"
frames="${BENCH_FRAMES:-150}"
jobs="${BENCH_JOBS:-2}"
conditions="${BENCH_CONDITIONS:-he4:clean:mh he4:noisy:mh he4:hard:mh ring8:clean:mh tri3:clean:mh he4:clean:proc}"
case "$half" in tune | check | all) ;; *) echo "usage: $0 [tune|check|all]" >&2; exit 2 ;; esac
if [ ! -d "$shared/data/mocap_more" ] || [ ! -f "$shared/data/body/base.obj" ]; then
  echo "[bench_wide] needs $shared/data/mocap_more and $shared/data/body: skipped" >&2
  exit 0
fi

source "$root/scripts/bench_split.sh"  # TUNE and CHECK

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/cases"

# One line per case: id half clip rig noise body seed. The MakeHuman body is drawn from the clip's
# name, so a clip keeps its body whatever else the bench holds.
{
  if [ "$half" != check ]; then for c in "${TUNE[@]}"; do echo "tune $c"; done; fi
  if [ "$half" != tune ]; then for c in "${CHECK[@]}"; do echo "check $c"; done; fi
} | python3 -c '
import sys
sys.path.insert(0, sys.argv[2])
from bench_bodies import bodies
conditions = [c.split(":") for c in sys.argv[1].split()]
n = 0
for line in sys.stdin:
    h, clip = line.split()
    mh, proc = bodies(clip)
    for rig, noise, body in conditions:
        n += 1
        print(n, h, clip, rig, noise, mh if body == "mh" else proc, n)
' "$conditions" "$root/scripts" >"$work/cases.txt"
total=$(wc -l <"$work/cases.txt")
echo "[bench_wide] $total cases ($half), $frames frames each, $jobs at a time"

run_case() {
  read -r id h clip rig noise body seed <<<"$1"
  local d="$work/c$id"
  mkdir -p "$d"
  if ! "$voxcap" synth --motion "$shared/data/$clip.bvh" --rig "$rig" --noise "$noise" --body "$body" \
      --body-assets "$shared/data/body" --frames "$frames" --seed "$seed" --out "$d/ds" --quiet \
      >/dev/null 2>"$d/synth.log"; then
    echo "[bench_wide] case $id ($clip $rig $noise): synth failed: $(tail -1 "$d/synth.log")" >&2
    return 0
  fi
  for p in track init_only; do
    local extra=()
    [ "$p" = track ] && read -r -a extra <<<"${BENCH_TRACK_ARGS:-}"
    "$voxcap" run "$root/pipelines/$p.yaml" --dataset "$d/ds" --out "$d/$p" --quiet "${extra[@]}" \
      >/dev/null 2>"$d/$p.log" || true
    "$voxcap" eval --truth "$d/ds/joints.csv" --estimate "$d/$p/joints.csv" --out "$d/$p/eval" \
      >/dev/null 2>&1 || true
  done
  if [ -n "${BENCH_KEEP:-}" ]; then
    local keep="$BENCH_KEEP/$id-$(basename "$clip")-$rig-$noise"
    mkdir -p "$keep"
    cp "$d/ds/joints.csv" "$keep/truth.csv"
    [ -f "$d/track/joints.csv" ] && cp "$d/track/joints.csv" "$keep/track.csv"
  fi
  python3 "$root/scripts/bench_wide_case.py" "$id" "$h" "$clip" "$rig" "$noise" "$body" "$d" \
    >"$work/cases/$id.json"
  rm -rf "$d"
  echo "[bench_wide] $(ls "$work/cases" | wc -l)/$total: $clip $rig $noise: $(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
print("%.1f mm" % r["mean"] if r.get("mean") is not None else "no pose")' "$work/cases/$id.json")"
}
export -f run_case
export work voxcap root shared frames total BENCH_TRACK_ARGS BENCH_KEEP
tr '\n' '\0' <"$work/cases.txt" | xargs -0 -P "$jobs" -I{} bash -c 'run_case "$@"' _ {}

python3 "$root/scripts/bench_wide_report.py" "$work/cases" "$frames" "${BENCH_TRACK_ARGS:-}" \
  "$conditions" >"$work/report.md"
# The default pipeline's figures are docs/benchmarks-wide.md; a variant's (BENCH_TRACK_ARGS) go
# beside them.
doc="$root/docs/benchmarks-wide.md"
[ -n "${BENCH_TRACK_ARGS:-}" ] && doc="$root/docs/benchmarks-wide-${BENCH_LABEL:-variant}.md"
if [ "$half" = all ]; then cp "$work/report.md" "$doc"; fi
cat "$work/report.md"
