#!/usr/bin/env bash
# Smoothing of the tracked motion (voxcap smooth): on the tune half's clips (scripts/bench_wide.sh),
# MakeHuman bodies, he4, clean and noisy masks, the default pipeline's joints raw, zero-phase
# (offline) and causal (online) at the given cut-off: Eq. (7) error and the jitter (mean joint
# acceleration, mm per frame squared, against the truth's own). Prints a table.
# Usage: scripts/bench_smooth.sh [CUTOFF_HZ]   (default 6; BENCH_FRAMES default 150)
source "$(dirname "$0")/bench_common.sh"
cutoff="${1:-6}"
frames="${BENCH_FRAMES:-150}"
if [ ! -d "$shared/data/mocap_more" ] || [ ! -f "$shared/data/body/base.obj" ]; then
  echo "[bench_smooth] needs $shared/data/mocap_more and $shared/data/body: skipped" >&2
  exit 0
fi
# The tune half of scripts/bench_wide.sh, and its body per clip.
mapfile -t clips < <(sed -n '/^TUNE=(/,/)/p' "$root/scripts/bench_wide.sh" | tr ' ()' '\n\n\n' | grep '/')
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| clip | masks | raw mean | offline mean | online mean | raw jitter | offline jitter | online jitter | truth jitter |"
echo "|---|---|---|---|---|---|---|---|---|"
for clip in "${clips[@]}"; do
  read -r body _ < <(python3 "$root/scripts/bench_bodies.py" "$clip")
  for noise in clean noisy; do
    d="$work/c"
    rm -rf "$d"
    "$voxcap" synth --motion "$shared/data/$clip.bvh" --rig he4 --noise "$noise" --body "$body" \
      --body-assets "$shared/data/body" --frames "$frames" --out "$d/ds" --quiet >/dev/null 2>&1 || continue
    "$voxcap" run "$root/pipelines/track.yaml" --dataset "$d/ds" --out "$d/run" --quiet >/dev/null 2>&1 || true
    [ -f "$d/run/joints.csv" ] || continue
    "$voxcap" smooth --in "$d/run/joints.csv" --out "$d/offline.csv" --cutoff "$cutoff" >/dev/null
    "$voxcap" smooth --in "$d/run/joints.csv" --out "$d/online.csv" --cutoff "$cutoff" --online >/dev/null
    python3 - "$clip" "$noise" "$d" "$voxcap" <<'PY'
import csv, math, subprocess, sys
clip, noise, d, voxcap = sys.argv[1:5]
def load(p):
    rows = {}
    for r in csv.DictReader(open(p)):
        vals = [r[k] for k in r if k != "frame"]
        if all(vals): rows[int(r["frame"])] = [float(v) for v in vals]
    return rows
def jitter(rows):
    s = n = 0
    for f in rows:
        if f - 1 in rows and f + 1 in rows:
            a, b, c = rows[f - 1], rows[f], rows[f + 1]
            for j in range(0, len(b), 3):
                s += math.sqrt(sum((c[j + k] - 2 * b[j + k] + a[j + k]) ** 2 for k in range(3))); n += 1
    return 1000 * s / n if n else float("nan")
def mean(p):
    out = subprocess.run([voxcap, "eval", "--truth", d + "/ds/joints.csv", "--estimate", p], capture_output=True, text=True).stdout
    return out.split("mean error ")[1].split(" mm")[0] if "mean error " in out else "-"
print(f"| {clip.split('/')[-1]} | {noise} | {mean(d + '/run/joints.csv')} | {mean(d + '/offline.csv')} | {mean(d + '/online.csv')} | "
      f"{jitter(load(d + '/run/joints.csv')):.2f} | {jitter(load(d + '/offline.csv')):.2f} | {jitter(load(d + '/online.csv')):.2f} | "
      f"{jitter(load(d + '/ds/joints.csv')):.2f} |")
PY
  done
done
