"""One case of scripts/bench_wide.sh: reads the two runs' evaluations and prints one JSON line."""
import csv
import json
import os
import sys

LOST_MM, BACK_MM = 150.0, 80.0  # the recovery rule: over 150 mm, back under 80 mm
# A frame shows the whole body when every true joint lies this far inside the rig's volume
# sideways: the skin reaches about this far past the joints (hands, feet, shoulders).
BODY_MARGIN_M = 0.15


def rig_volume(path):
    """(min, max) of the dataset's rig.yaml volume, read without an OpenCV-YAML parser."""
    lines = [l.strip() for l in open(path)]
    i = lines.index("volume:")
    bounds = {}
    for key in ("min:", "max:"):
        j = lines.index(key, i)
        bounds[key] = [float(lines[j + k][2:]) for k in (1, 2, 3)]
    return bounds["min:"], bounds["max:"]


def whole_body_frames(truth_csv, rig_yaml):
    """The frames whose true joints all lie inside the volume by BODY_MARGIN_M in x and y."""
    if not (os.path.exists(truth_csv) and os.path.exists(rig_yaml)):
        return None
    lo, hi = rig_volume(rig_yaml)
    inside = set()
    for r in csv.DictReader(open(truth_csv)):
        ok = True
        for k, v in r.items():
            axis = k[-2:]
            if k == "frame" or axis not in ("_x", "_y") or v == "":
                continue
            a = 0 if axis == "_x" else 1
            ok = ok and lo[a] + BODY_MARGIN_M <= float(v) <= hi[a] - BODY_MARGIN_M
        if ok:
            inside.add(int(r["frame"]))
    return inside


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
    # The "first pose on frame 0" and "no clip ends lost" hold where the whole body is in
    # view: a subject who walks into or out of the volume cannot be posed there.
    whole = whole_body_frames(os.path.join(d, "ds", "joints.csv"), os.path.join(d, "ds", "rig.yaml"))
    in_view = [(f, e) for f, e in frames if whole is None or f in whole]
    out["first_whole_body"] = in_view[0][0] if in_view else None
    out["first_pose_ok"] = (bool(in_view) and out["first_pose"] is not None and
                            out["first_pose"] <= in_view[0][0])
    last = in_view[-1][1] if in_view else None
    out["ends_lost"] = bool(in_view) and (last is None or last > LOST_MM)
    joints = t.get("per_joint_mean_mm") or {}
    wrists = [joints.get(j) for j in ("l_wrist", "r_wrist") if joints.get(j) is not None]
    out["wrists"] = sum(wrists) / len(wrists) if wrists else None
    b = out["init_only"] or {}
    out["base_mean"] = b.get("mean_mm")
    out["base_missing"] = b.get("frames_missing")
    print(json.dumps(out))


main()
