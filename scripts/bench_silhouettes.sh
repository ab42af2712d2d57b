#!/usr/bin/env bash
# Silhouettes from colour video: synthetic captures in a textured room (`voxcap synth --images
# --scene room:...`: tiled floor, panelled walls with posters, a lamp's soft shadow on the floor and
# the walls, white balance per camera, exposure drift, sensor noise), subjects of light to dark skin
# in dark, wall-coloured or bright clothes. Per case: the extracted masks against the true ones
# (IoU mean and 10th percentile, the fraction of the person missed, the false-positive fraction),
# the same from one view (no consistency) and with the shadow model's colour tests alone (the
# baselines, in the same run), and the
# tracking error from the extracted masks (pipelines/track_from_images.yaml, one core, with its
# speed, and its speed on the same capture written as JPEG frames, on one core and two threads)
# against the error from the true masks (pipelines/track.yaml). Then the same capture
# without its background.png: the masks from the background estimated from the capture
# (background: auto) against the median of frames, and the tracking error from them. Writes
# docs/benchmarks-silhouettes.md.
# Usage: scripts/bench_silhouettes.sh [FRAMES]   (default 80 frames per case)
source "$(dirname "$0")/bench_common.sh"
frames="${1:-80}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Each case: motion rig scene body. The CMU clips are from the tracking bench's tune half.
mh=0
[ -f "$shared/data/body/base.obj" ] && mh=1
[ -d "$shared/data/mocap" ] && have_mocap=1 || have_mocap=0
walk=builtin:walk run=builtin:jog
if [ "$have_mocap" = 1 ]; then
  walk="$shared/data/mocap/cmu_dazfriendly/02_01.bvh"
  run="$shared/data/mocap/cmu_dazfriendly/09_01.bvh"
fi
body() {  # a MakeHuman body drawn from the case number, or the procedural body without the assets
  if [ "$mh" = 1 ]; then python3 -c "
import sys; sys.path.insert(0, '$root/scripts')
from bench_bodies import bodies
print(bodies('silhouettes-$1')[0])"; else echo procedural; fi
}
cases=("$walk he4 room:skin=1,clothes=dark"
       "$walk he4 room:skin=0.6,clothes=wall"
       "$walk he4 room:skin=0,clothes=bright"
       "$run he4 room:skin=0.9,clothes=wall"
       "$run tri3 room:skin=0.3,clothes=dark"
       "$walk tri3 room:skin=0.8,clothes=any"
       "$walk he4 plain")
rows="$work/rows.md"
: >"$rows"
i=0
for c in "${cases[@]}"; do
  read -r motion rig scene <<<"$c"
  i=$((i + 1))
  b="$(body "$i")"
  ds="$work/ds$i"
  echo "[bench_silhouettes] case $i: $(basename "$motion") $rig $scene ${b%%:*}"
  "$voxcap" synth --motion "$motion" --rig "$rig" --body "$b" --body-assets "$shared/data/body" \
    --images --scene "$scene" --frames "$frames" --seed "$i" --out "$ds" --quiet >/dev/null
  # The same capture with JPEG frames, as cameras and video deliver them, for the speed alone.
  "$voxcap" synth --motion "$motion" --rig "$rig" --body "$b" --body-assets "$shared/data/body" \
    --images --scene "$scene" --frames "$frames" --seed "$i" --image-format jpg --out "$ds.jpg" \
    --quiet >/dev/null
  score() {  # masks extracted from dataset $1 with extra options $2...: the masks' figures
    local data="$1"
    shift
    rm -rf "$work/sil"
    "$voxcap" run "$root/pipelines/silhouettes_from_images.yaml" --dataset "$data" --out "$work/sil" \
      --quiet "$@" >/dev/null 2>&1
    "$voxcap" masks --truth "$ds" --estimate "$work/sil/dumps/silhouette.extract"
  }
  ours="$(score "$ds")"
  one="$(score "$ds" --silhouette.extract.consistency=false)"
  base="$(score "$ds" --silhouette.extract.consistency=false --silhouette.extract.shadow_texture=false)"
  # The JPEG frames' masks, and both without the texture test's significance (the baseline).
  jpg="$(score "$ds.jpg")"
  nosig="$(score "$ds" --silhouette.extract.shadow_min_significance=0)"
  jpg_nosig="$(score "$ds.jpg" --silhouette.extract.shadow_min_significance=0)"
  # The same capture without its plate (links to its frames, truth and rig).
  np="$work/noplate$i"
  mkdir -p "$np"
  ln -s "$ds/rig.yaml" "$ds/joints.csv" "$np/"
  for cam in "$ds"/*/; do
    mkdir -p "$np/$(basename "$cam")"
    ln -s "$cam/image" "$cam/silhouette" "$np/$(basename "$cam")/"
  done
  est="$(score "$np")"
  med="$(score "$np" --silhouette.extract.background=median)"
  "$voxcap" run "$root/pipelines/track_from_images.yaml" --dataset "$np" --out "$work/np$i" \
    --quiet >/dev/null 2>&1 || true
  one_core "$voxcap" run "$root/pipelines/track_from_images.yaml" --dataset "$ds" --out "$work/img$i" \
    >"$work/img$i.log" 2>&1 || true
  "$voxcap" run "$root/pipelines/track.yaml" --dataset "$ds" --out "$work/true$i" --quiet >/dev/null 2>&1 || true
  one_core "$voxcap" run "$root/pipelines/track_from_images.yaml" --dataset "$ds.jpg" \
    --out "$work/jpg$i" >"$work/jpg$i.log" 2>&1 || true
  "$voxcap" run "$root/pipelines/track_from_images.yaml" --dataset "$ds.jpg" --threads 2 \
    --out "$work/jpg2_$i" >"$work/jpg2_$i.log" 2>&1 || true
  err() { "$voxcap" eval --truth "$ds/joints.csv" --estimate "$1/joints.csv" 2>/dev/null |
            sed -n 's/.*mean error \([0-9.]*\) mm.*/\1/p'; }
  e_img="$(err "$work/img$i")"
  e_true="$(err "$work/true$i")"
  e_np="$(err "$work/np$i")"
  e_jpg="$(err "$work/jpg$i")"
  rate() { sed -n 's/.* at \([0-9.]*\) fps end to end.*/\1/p' "$1" | tail -1; }
  fps="$(rate "$work/img$i.log")"
  fps_jpg="$(rate "$work/jpg$i.log")"
  fps_jpg2="$(rate "$work/jpg2_$i.log")"
  python3 - "$ours" "$one" "$base" "${e_img:-}" "${e_true:-}" "${fps:-}" "$(basename "$motion")" "$rig" \
    "$scene" "$b" "$est" "$med" "${e_np:-}" "${fps_jpg:-}" "${fps_jpg2:-}" "$jpg" "$nosig" \
    "$jpg_nosig" "${e_jpg:-}" >>"$rows" <<'EOF'
import re, sys
(ours, one, base, e_img, e_true, fps, motion, rig, scene, body, est, med, e_np, fps_jpg,
 fps_jpg2, jpg, nosig, jpg_nosig, e_jpg) = sys.argv[1:]
def figures(text):
    m = re.search(r"IoU mean ([\d.]+), 10th percentile ([\d.]+); person missed ([\d.]+)%, "
                  r"false positive ([\d.]+)%", text)
    return [float(v) for v in m.groups()] if m else [None] * 4
o, v, b = figures(ours), figures(one), figures(base)
# The same masks over the frames with every true joint inside the rig's volume.
inside = re.search(r"inside the capture volume \((\d+) frames.*IoU mean ([\d.]+), 10th percentile "
                   r"([\d.]+)", ours)
inside = inside.groups() if inside else ("-", None, None)
e, m = figures(est), figures(med)
j, n0, j0 = figures(jpg), figures(nosig), figures(jpg_nosig)
f = lambda v, p="%.3f": "-" if v is None else p % v
ratio = "-" if not (e_img and e_true) else "%.2f" % (float(e_img) / float(e_true))
body = body.replace("makehuman:", "MH ").replace("procedural", "proc.")
cells = [motion, rig, f"`{scene}`", body, f(o[0]), f(o[1]), f(o[2], "%.1f%%"), f(o[3], "%.1f%%"),
         inside[0], f(inside[1] and float(inside[1])), f(inside[2] and float(inside[2])),
         f(v[0]), f(v[1]), f(v[2], "%.1f%%"), f(v[3], "%.1f%%"), f(b[0]), f(b[1]),
         f(j[0]), f(j[1]), f(j[2], "%.1f%%"), e_jpg or "-", f(n0[0]), f(n0[1]), f(j0[0]), f(j0[1]),
         e_img or "-", e_true or "-", ratio, fps or "-", fps_jpg or "-", fps_jpg2 or "-",
         f(e[0]), f(e[1]), f(m[0]), f(m[1]), e_np or "-"]
print("| " + " | ".join(cells) + " |")
EOF
  tail -1 "$rows"
done

doc="$root/docs/benchmarks-silhouettes.md"
{
  echo "# Silhouettes from colour video"
  echo
  echo "Written by \`scripts/bench_silhouettes.sh\` on $(date -u +%F) ($(uname -m)), $frames frames per case at 60 fps."
  echo "Each case is a synthetic capture whose true masks the generator rendered. \`room\` scenes:"
  echo "a textured room seen through its own geometry, a lamp's soft shadow of the subject on the floor"
  echo "and the walls, white balance per camera, exposure drift (±6%) and sensor noise (σ 3 grey levels);"
  echo "\`skin\` runs from light (0) to dark (1), \`clothes=wall\` is a shirt of the wall's colour at 72% of"
  echo "its brightness (what a colour-only shadow test takes for shadow). \`plain\` is the older look."
  echo
  echo "Masks: \`silhouette.extract\` on background.png as the pipelines run it (texture test, and the"
  echo "other cameras deciding the shadows no texture confirms, a shadow on the floor kept a shadow, the"
  echo "clean-up closing before it opens), scored by \`voxcap masks\`; \`inside\`: the same masks over the"
  echo "frames whose every true joint lies inside the rig's capture volume (outside it the cameras do not"
  echo "decide together, and nothing is carved or tracked); \`one view\`:"
  echo "the same with \`consistency: false\`; \`colour only\`: also \`shadow_texture: false\`; \`JPEG\`:"
  echo "the masks of the same capture written as JPEG frames (quality 95), with the tracking error from"
  echo "them; \`no significance\`: PNG and JPEG masks with \`shadow_min_significance: 0\` (a few"
  echo "pixels' correlation may confirm a shadow; the baseline of that option); all in the"
  echo "same run. Errors: Eq. (7), mm, from"
  echo "\`pipelines/track_from_images.yaml\` (extracted masks) and \`pipelines/track.yaml\` (true"
  echo "masks); \`fps\`: the extracted-mask run end to end on one core, 656x490 frames (PNG: decoding"
  echo "them takes about 7 ms per camera, sensor noise leaving little to compress); \`fps, JPEG\`: the"
  echo "same capture written as JPEG (quality 95, 1.3 ms per camera to decode), on one core and with"
  echo "\`--threads 2\`."
  echo "\`no plate\`: the same capture without background.png, masks from the background estimated"
  echo "from the capture (\`background: auto\`, docs/method.md) and from the median of frames, and the"
  echo "tracking error from the estimated one's."
  echo
  echo "| motion | rig | scene | body | IoU mean | IoU p10 | missed | false pos. | inside: frames | IoU mean | p10 | one view: IoU mean | p10 | missed | false pos. | colour only: IoU mean | p10 | JPEG: IoU mean | p10 | missed | error | no significance: IoU mean | p10 | JPEG: IoU mean | p10 | error, extracted | error, true masks | ratio | fps | fps, JPEG | fps, JPEG, 2 threads | no plate: IoU mean | p10 | median: IoU mean | p10 | error, no plate |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  cat "$rows"
} >"$doc"
cat "$doc"
