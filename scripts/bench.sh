#!/usr/bin/env bash
# End-to-end benchmark: a suite of synthetic captures, each run through the default pipeline
# (pipelines/track.yaml) and, in the same run, through the baseline (pipelines/init_only.yaml:
# initialisation on every frame, no tracking). One core, 2 cm voxels. Writes docs/benchmarks.md.
# Usage: scripts/bench.sh [FRAMES]   (default 300 frames per case; BENCH_REPEATS tracked runs per
# case for the speed figures, default 3, the fastest reported)
source "$(dirname "$0")/bench_common.sh"
frames="${1:-300}"
repeats="${BENCH_REPEATS:-3}"  # tracked runs per case, for speed (the fastest is reported)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Each case: motion rig noise body.
cases=("builtin:combo he4 clean procedural" "builtin:combo he4 noisy procedural" "builtin:combo tri3 clean procedural"
       "builtin:gestures he4 clean procedural")
if [ -d "$shared/data/mocap" ]; then
  for clip in cmu_mbfriendly/12_03 cmu_mbfriendly/131_01 cmu_dazfriendly/02_01 cmu_dazfriendly/09_01 cmu_asfnames/16_01; do
    cases+=("$shared/data/mocap/$clip.bvh he4 clean procedural")
  done
  cases+=("$shared/data/mocap/cmu_mbfriendly/12_03.bvh he4 noisy procedural")
else
  echo "[bench] $shared/data is absent: built-in motions only"
fi
if [ -f "$shared/data/body/base.obj" ]; then
  cases+=("builtin:combo he4 clean makehuman" "builtin:combo he4 noisy makehuman")
  [ -d "$shared/data/mocap" ] && cases+=("$shared/data/mocap/cmu_mbfriendly/12_03.bvh he4 clean makehuman"
                                          "$shared/data/mocap/cmu_dazfriendly/02_03.bvh tri3 clean makehuman")
else
  echo "[bench] $shared/data/body is absent: procedural body only"
fi
# A forward jump, last so that the cases above keep their numbers and seeds.
if [ -d "$shared/data/mocap" ]; then
  cases+=("$shared/data/mocap/cmu_dazfriendly/13_11.bvh he4 clean procedural")
  [ -f "$shared/data/body/base.obj" ] && cases+=("$shared/data/mocap/cmu_dazfriendly/13_11.bvh he4 clean makehuman")
fi
results="$work/results.jsonl"
i=0
for c in "${cases[@]}"; do
  read -r motion rig noise body <<<"$c"
  i=$((i + 1))
  ds="$work/ds$i"
  echo "[bench] case $i: $motion, $rig, $noise, $body body"
  "$voxcap" synth --motion "$motion" --rig "$rig" --noise "$noise" --body "$body" --body-assets "$shared/data/body" \
    --frames "$frames" --seed "$i" --out "$ds" --quiet >/dev/null
  for p in track init_only; do
    one_core "$voxcap" run "$root/pipelines/$p.yaml" --dataset "$ds" --out "$work/$p$i" --quiet >/dev/null 2>"$work/$p$i.log" || true
    "$voxcap" eval --truth "$ds/joints.csv" --estimate "$work/$p$i/joints.csv" --out "$work/$p$i/eval" >/dev/null
  done
done
# The tracked runs again, for their speed: the machine's speed drifts by a third for minutes at a
# time, so the fastest of a case's runs is the figure (their poses are the same, checked below).
# Each repeat goes over all the cases in turn, so that a case's runs lie minutes apart rather than
# inside one slow spell (run back to back, all three of a case's runs can fall in one).
for r in $(seq 2 "$repeats"); do
  echo "[bench] tracked runs again ($r of $repeats)"
  for i in $(seq 1 "${#cases[@]}"); do
    one_core "$voxcap" run "$root/pipelines/track.yaml" --dataset "$work/ds$i" --out "$work/track$i.r$r" --quiet >/dev/null 2>&1 || true
  done
done
i=0
for c in "${cases[@]}"; do
  read -r motion rig noise body <<<"$c"
  i=$((i + 1))
  python3 - "$motion $body" "$rig" "$noise" "$work/track$i" "$work/init_only$i" "$work/track$i.log" "$repeats" >>"$results" <<'PY'
import json, sys
motion, rig, noise, track, base, log, repeats = sys.argv[1:8]
def load(d):
    return json.load(open(d + "/eval/eval.json")), json.load(open(d + "/run.json"))
te, tr = load(track)
be, br = load(base)
for r in range(2, int(repeats) + 1):
    again = f"{track}.r{r}"
    if open(again + "/joints.csv").read() != open(track + "/joints.csv").read():
        sys.exit(f"[bench] {again}: the repeated run's poses differ from the first's")
    run = json.load(open(again + "/run.json"))
    if run["fps_end_to_end"] > tr["fps_end_to_end"]: tr = run
# Re-initialisations kept: those that succeeded, less those the tracked pose beat.
lines = open(log).readlines()
reinit = sum("re-initialised (" in l for l in lines) - sum("kept the tracked pose" in l for l in lines)
over150 = 0
for line in open(track + "/eval/per_frame.csv").readlines()[1:]:
    cells = line.split(",")
    if cells[1] and float(cells[1]) > 150: over150 += 1
name = motion.split("/")[-1] if "/" in motion else motion
name = name.replace(".bvh", "")
print(json.dumps({"case": f"{name} {rig} {noise}", "track": te, "base": be, "track_run": tr, "base_run": br,
                  "reinit": reinit, "over150": over150}))
PY
done
python3 - "$results" "$root/docs/benchmarks.md" "$frames" "$repeats" <<'PY'
import json, sys, platform, datetime
rows = [json.loads(l) for l in open(sys.argv[1])]
out = open(sys.argv[2], "w")
f = lambda v: "-" if v is None else f"{v:.1f}"
out.write("# Benchmarks\n\n")
out.write(f"Written by `scripts/bench.sh` on {datetime.date.today()} ({platform.processor() or platform.machine()}), "
          f"{sys.argv[3]} frames per case, 2 cm voxels, one core (taskset). Synthetic captures from `voxcap synth`; "
          "each case names its motion, body (procedural ellipsoids, or the MakeHuman mesh: a body the tracker was "
          "never tuned on), rig and noise. Errors are the paper's Eq. (7) in mm; "
          "the baseline is `pipelines/init_only.yaml`, initialisation on every frame without tracking, "
          "measured in the same run. Baseline errors are over the frames where it initialised "
          "(`missing` counts the others). Track fps and the stage times are those of the fastest of "
          f"{sys.argv[4]} runs of each case, the repeats made after all the cases' first runs, so minutes apart "
          "(the machine's speed drifts by up to a third for minutes at a time; "
          "the runs' poses are checked identical); baseline fps from one run. These 16 cases are all on tuned clips; "
          "`docs/benchmarks-wide.md` (`scripts/bench_wide.sh`) measures clips split into a tune and a check half.\n\n")
out.write("| case | track mean | track p95 | frames > 150 mm | re-inits | track fps | baseline mean | baseline p95 | baseline missing | baseline fps | mean ratio track/baseline |\n")
out.write("|---|---|---|---|---|---|---|---|---|---|---|\n")
for r in rows:
    t, b = r["track"], r["base"]
    ratio = (t["mean_mm"] / b["mean_mm"]) if t["mean_mm"] and b["mean_mm"] else None
    out.write(f"| {r['case']} | {f(t['mean_mm'])} | {f(t['p95_mm'])} | {r['over150']} | {r['reinit']} | "
              f"{f(r['track_run']['fps_end_to_end'])} | {f(b['mean_mm'])} | {f(b['p95_mm'])} | {b['frames_missing']} | "
              f"{f(r['base_run']['fps_end_to_end'])} | {('%.2f' % ratio) if ratio else '-'} |\n")
out.write("\n## Milliseconds per frame per stage (default pipeline)\n\n")
stages = [s["type"] for s in rows[0]["track_run"]["stages"]]
out.write("| case | " + " | ".join(stages) + " |\n|---|" + "---|" * len(stages) + "\n")
for r in rows:
    out.write(f"| {r['case']} | " + " | ".join(f(s['mean_ms']) for s in r["track_run"]["stages"]) + " |\n")
out.write("\n## Mean error per joint (default pipeline), mm\n\n")
joints = list(rows[0]["track"]["per_joint_mean_mm"].keys())
out.write("| case | " + " | ".join(joints) + " |\n|---|" + "---|" * len(joints) + "\n")
for r in rows:
    out.write(f"| {r['case']} | " + " | ".join(f(r['track']['per_joint_mean_mm'][j]) for j in joints) + " |\n")
out.write("\nTargets (issue): mean under 30 mm clean and 45 mm noisy on he4, no frame over 150 mm except just before "
          "a recovery, 60 fps end to end. See the table for where voxcap stands.\n")
print(open(sys.argv[2]).read())
PY
