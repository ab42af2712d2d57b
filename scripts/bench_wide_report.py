"""docs/benchmarks-wide.md from scripts/bench_wide.sh's per-case JSON lines: the tune and check
halves side by side, the issue's targets on both, and every case."""
import datetime
import glob
import json
import platform
import statistics
import sys

cases = [json.loads(open(p).read()) for p in glob.glob(sys.argv[1] + "/*.json") if open(p).read().strip()]
cases.sort(key=lambda c: c["id"])
frames = sys.argv[2]
track_args = sys.argv[3] if len(sys.argv) > 3 else ""
conditions = sys.argv[4] if len(sys.argv) > 4 else ""
f1 = lambda v: "-" if v is None else f"{v:.1f}"


def means(rows, key="mean"):
    return [r[key] for r in rows if r.get(key) is not None]


def med(v):
    return statistics.median(v) if v else None


def avg(v):
    return sum(v) / len(v) if v else None


print("# Generalisation benchmark\n")
print(f"Written by `scripts/bench_wide.sh` on {datetime.date.today()} ({platform.machine()}), {frames} frames "
      "per case at 60 fps, 2 cm voxels. Every usable CMU clip of `../shared/data` (`mocap/` and `mocap_more/`) "
      "on a MakeHuman body drawn per clip (gender, weight, muscle, height) and on the procedural body, through "
      "the he4, ring8 and tri3 rigs, with clean, noisy and hard masks. Errors are the paper's Eq. (7) in mm. "
      "The clips are split once, by clip, into a **tune** half (the eight clips tuned on before, and ten "
      "more) and a **check** half (`scripts/bench_split.sh`); designs are chosen on the tune half only. "
      "`default` is `pipelines/track.yaml`; its arm pose prior (`pipelines/arm_poses.csv`) is learned from the "
      "tune clips' motion, so the tune half's default figures are in-sample. `paper init` is "
      "`pipelines/init_only.yaml`, the paper's Sec. 3 initialisation on every frame, its mean over the frames "
      "it initialised.\n")
if conditions:
    print(f"Cases per clip (rig:masks:body): `{conditions}`.\n")
if track_args:
    print(f"**Variant:** the default pipeline run with `{track_args}`.\n")

print("## Per condition, both halves\n")
print("A case's figure is its mean over its frames; the columns summarise the cases of a condition. "
      "`first pose`: cases posed on the first frame whose whole body is in the rig's volume (from the "
      "generator's joints); `recovered`: cases where every frame over 150 mm is followed by one under 80 mm "
      "within 15 frames; `ends lost`: the last whole-body frame over 150 mm or without a pose.\n")
print("| half | rig | masks | body | cases | median | mean | worst | cases > 60 | wrists | first pose | "
      "recovered | ends lost | paper init median | paper init missing |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
order = []
for c in cases:
    k = (c["rig"], c["noise"], c["body"])
    if k not in order:
        order.append(k)
for k in order:
    for half in ("tune", "check"):
        rows = [c for c in cases if (c["rig"], c["noise"], c["body"]) == k and c["half"] == half]
        if not rows:
            continue
        m = means(rows)
        missing = [c["base_missing"] / c["frames"] for c in rows if c.get("base_missing") is not None and c["frames"]]
        print(f"| {half} | {k[0]} | {k[1]} | {k[2]} | {len(rows)} | {f1(med(m))} | {f1(avg(m))} | "
              f"{f1(max(m) if m else None)} | {sum(1 for v in m if v > 60)} | {f1(avg(means(rows, 'wrists')))} | "
              f"{sum(1 for c in rows if c.get('first_pose_ok'))} | "
              f"{sum(1 for c in rows if c['recovery'] is not None and c['recovery'] <= 15)} | "
              f"{sum(1 for c in rows if c['ends_lost'])} | {f1(med(means(rows, 'base_mean')))} | "
              f"{'-' if not missing else '%.0f%%' % (100 * avg(missing))} |")

print("\n## The tracking issue's targets (he4, MakeHuman bodies)\n")
print("| target | tune | check |")
print("|---|---|---|")


def target_rows(half):
    sel = lambda noise, rig="he4": [c for c in cases if c["half"] == half and c["rig"] == rig and
                                    c["noise"] == noise and c["body"] == "makehuman"]
    out = {}
    clean = sel("clean")
    out["clean mean <= 35 mm"] = f1(avg(means(clean)))
    out["no clean clip over 60 mm"] = f"{sum(1 for v in means(clean) if v > 60)} over"
    out["noisy mean <= 45 mm"] = f1(avg(means(sel("noisy"))))
    out["hard mean <= 55 mm"] = f1(avg(means(sel("hard"))))
    out["wrists <= 60 mm (clean)"] = f1(avg(means(clean, "wrists")))
    allhe4 = sel("clean") + sel("noisy") + sel("hard")
    out["first pose on the first whole-body frame"] = (
        f"{sum(1 for c in allhe4 if c.get('first_pose_ok'))} of {len(allhe4)}")
    out["back under 80 mm within 15 frames"] = (
        f"{sum(1 for c in allhe4 if c['recovery'] is not None and c['recovery'] <= 15)} of {len(allhe4)}")
    out["no clip ends lost"] = f"{sum(1 for c in allhe4 if c['ends_lost'])} lost"
    he4 = avg(means(clean))
    for rig in ("ring8", "tri3"):
        r = avg(means(sel("clean", rig)))
        out[f"{rig} within 10 mm of he4 (clean)"] = "-" if r is None or he4 is None else f"{r - he4:+.1f}"
    return out


t, c = target_rows("tune"), target_rows("check")
for k in t:
    print(f"| {k} | {t[k]} | {c[k]} |")

print("\n## Every case\n")
print("| half | clip | rig | masks | body | mean | p95 | wrists | frames > 150 | first pose (first whole body) | longest recovery | "
      "paper init mean | paper init missing |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for c in cases:
    rec = "never" if c["recovery"] is None else str(c["recovery"])
    body = c["body_spec"].replace("makehuman:", "MH ").replace("procedural:", "proc. ")
    print(f"| {c['half']} | {c['clip']} | {c['rig']} | {c['noise']} | {body} | {f1(c['mean'])} | {f1(c['p95'])} | "
          f"{f1(c['wrists'])} | {c['over150']} | {'-' if c['first_pose'] is None else c['first_pose']} ({'-' if c.get('first_whole_body') is None else c['first_whole_body']}) | {rec} | "
          f"{f1(c['base_mean'])} | {c['base_missing'] if c['base_missing'] is not None else '-'} |")
