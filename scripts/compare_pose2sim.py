#!/usr/bin/env python3
"""Tracked joints.csv against Pose2Sim's own 3D result of the same frames (a peer's estimate, not
truth). Joint mapping as ../shared/data/real/pose2sim_balancing/README.md gives it: head = Head,
neck = Neck, pelvis = the midpoint of LHip and RHip, the rest by name. The .trc's X, Y, Z are the
world's Y, Z, X. Row k of the .trc (Frame# k + 1) is dataset frame k.

usage: compare_pose2sim.py JOINTS_CSV TRC [--json OUT]
"""
import json
import math
import sys

JOINTS = ["head", "neck", "pelvis", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist",
          "r_wrist", "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle", "r_ankle"]
TRC_NAME = {"head": "Head", "neck": "Neck", "l_shoulder": "LShoulder", "r_shoulder": "RShoulder",
            "l_elbow": "LElbow", "r_elbow": "RElbow", "l_wrist": "LWrist", "r_wrist": "RWrist",
            "l_hip": "LHip", "r_hip": "RHip", "l_knee": "LKnee", "r_knee": "RKnee",
            "l_ankle": "LAnkle", "r_ankle": "RAnkle"}


def read_trc(path):
    lines = open(path).read().splitlines()
    names = [n for n in lines[3].split("\t")[2:] if n.strip()]
    frames = {}
    for line in lines[5:]:
        cells = line.split("\t")
        if len(cells) < 2 + 3 * len(names) or not cells[0].strip():
            continue
        k = int(float(cells[0])) - 1
        marker = {}
        for i, n in enumerate(names):
            x, y, z = (float(v) for v in cells[2 + 3 * i: 5 + 3 * i])
            marker[n] = (z, x, y)  # world x, y, z
        joints = {j: marker[TRC_NAME[j]] for j in TRC_NAME}
        joints["pelvis"] = tuple(0.5 * (a + b) for a, b in zip(marker["LHip"], marker["RHip"]))
        frames[k] = joints
    return frames


def read_joints(path):
    lines = open(path).read().splitlines()
    header = lines[0].split(",")
    frames = {}
    for line in lines[1:]:
        cells = line.split(",")
        row = dict(zip(header, cells))
        if any(row.get(j + "_x", "") == "" for j in JOINTS):
            frames[int(row["frame"])] = None
            continue
        frames[int(row["frame"])] = {
            j: tuple(float(row[j + a]) for a in ("_x", "_y", "_z")) for j in JOINTS}
    return frames


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    tracked, peer = read_joints(sys.argv[1]), read_trc(sys.argv[2])
    frames = sorted(peer)
    posed = [k for k in frames if tracked.get(k)]
    per_joint = {j: [] for j in JOINTS}
    for k in posed:
        for j in JOINTS:
            per_joint[j].append(math.dist(tracked[k][j], peer[k][j]))
    mean = {j: (sum(v) / len(v) if v else float("nan")) for j, v in per_joint.items()}
    per_frame = {k: sum(math.dist(tracked[k][j], peer[k][j]) for j in JOINTS) / len(JOINTS)
                 for k in posed}
    every = [d for v in per_joint.values() for d in v]
    overall = sum(every) / len(every) if every else float("nan")
    print(f"frames with a pose: {len(posed)} of {len(frames)}")
    print(f"mean distance to Pose2Sim over 15 joints: {1000 * overall:.1f} mm")
    if per_frame:
        ordered = sorted(per_frame.values())
        print(f"per frame: median {1000 * ordered[len(ordered) // 2]:.1f} mm; "
              f"{sum(d < 0.06 for d in ordered)} frames under 60 mm, "
              f"{sum(d < 0.1 for d in ordered)} under 100 mm")
    print("per joint (mm): " + ", ".join(f"{j} {1000 * mean[j]:.0f}" for j in JOINTS))
    if "--json" in sys.argv:
        out = sys.argv[sys.argv.index("--json") + 1]
        json.dump({"frames": len(frames), "posed": len(posed), "mean_mm": 1000 * overall,
                   "per_joint_mm": {j: 1000 * m for j, m in mean.items()},
                   "per_frame_mm": {str(k): 1000 * d for k, d in per_frame.items()}}, open(out, "w"),
                  indent=2)


if __name__ == "__main__":
    main()
