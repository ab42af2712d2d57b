"""One case of scripts/bench_wide.sh: reads the two runs' evaluations and prints one JSON line."""
import csv
import json
import os
import sys

LOST_MM, BACK_MM = 150.0, 80.0  # the recovery rule: over 150 mm, back under 80 mm


def per_frame(path):
    """(frame, error or None) per frame of an eval's per_frame.csv; [] when the run left none."""
    if not os.path.exists(path):
        return []
    rows = []
    for r in csv.DictReader(open(path)):
        rows.append((int(r["frame"]), None if r["missing"] == "1" else float(r["error_mm"])))
    return rows


def recovery(errors):
    """The longest run of frames from a frame over LOST_MM to the next under BACK_MM (None: never)."""
    worst, lost_at = 0, None
    for i, e in enumerate(errors):
        if lost_at is None and e is not None and e > LOST_MM:
            lost_at = i
        elif lost_at is not None and e is not None and e < BACK_MM:
            worst, lost_at = max(worst, i - lost_at), None
    return None if lost_at is not None else worst


def main():
    cid, half, clip, rig, noise, body, d = sys.argv[1:8]
    out = {"id": int(cid), "half": half, "clip": clip.split("/")[-1], "path": clip, "rig": rig,
           "noise": noise, "body": body.split(":")[0], "body_spec": body}
    for p in ("track", "init_only"):
        ev = os.path.join(d, p, "eval", "eval.json")
        out[p] = json.load(open(ev)) if os.path.exists(ev) else None
    t = out["track"] or {}
    frames = per_frame(os.path.join(d, "track", "eval", "per_frame.csv"))
    errors = [e for _, e in frames]
    out["mean"] = t.get("mean_mm")
    out["p95"] = t.get("p95_mm")
    out["frames"] = len(frames)
    out["first_pose"] = next((f for f, e in frames if e is not None), None)
    out["over150"] = sum(1 for e in errors if e is not None and e > LOST_MM)
    out["recovery"] = recovery(errors)
    tail = [e for e in errors[-15:]]
    out["ends_lost"] = bool(tail) and (tail[-1] is None or tail[-1] > LOST_MM)
    joints = t.get("per_joint_mean_mm") or {}
    wrists = [joints.get(j) for j in ("l_wrist", "r_wrist") if joints.get(j) is not None]
    out["wrists"] = sum(wrists) / len(wrists) if wrists else None
    b = out["init_only"] or {}
    out["base_mean"] = b.get("mean_mm")
    out["base_missing"] = b.get("frames_missing")
    print(json.dumps(out))


main()
