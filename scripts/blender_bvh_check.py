# Imports a voxcap poses.bvh with Blender's own BVH importer and compares its joint positions with
# the run's joints.csv. Run by scripts/check_bvh_blender.sh; usage:
#   blender -b --python scripts/blender_bvh_check.py -- OUT/poses.bvh OUT/joints.csv
import builtins
import csv
import math
import sys

import bpy

# Debian 12's Blender 3.4 BVH importer opens files with mode 'rU', which its Python 3.11 rejects.
_open = builtins.open
builtins.open = lambda f, mode="r", *a, **k: _open(f, mode.replace("U", ""), *a, **k)

bvh, joints_csv = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
# Blender is Z up: importing the Y-up file this way gives back voxcap's world axes.
bpy.ops.import_anim.bvh(filepath=bvh, global_scale=1.0, axis_forward="-Z", axis_up="Y", frame_start=1)
arm = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"][0]
bones = {"LeftUpLeg": "l_hip", "LeftLeg": "l_knee", "LeftFoot": "l_ankle", "RightUpLeg": "r_hip",
         "RightLeg": "r_knee", "RightFoot": "r_ankle", "Neck": "neck", "LeftArm": "l_shoulder",
         "LeftForeArm": "l_elbow", "LeftHand": "l_wrist", "RightArm": "r_shoulder", "RightForeArm": "r_elbow",
         "RightHand": "r_wrist"}
rows = [r for r in csv.DictReader(open(joints_csv)) if r["pelvis_x"]]
start = int(arm.animation_data.action.frame_range[0])
worst = 0.0
for k, row in enumerate(csv.DictReader(open(joints_csv))):
    if not row["pelvis_x"]:
        continue  # the BVH repeats a pose there; joints.csv has none
    bpy.context.scene.frame_set(start + k)
    for bone, joint in bones.items():
        p = arm.matrix_world @ arm.pose.bones[bone].head
        q = [float(row[joint + a]) for a in ("_x", "_y", "_z")]
        worst = max(worst, math.dist((p.x, p.y, p.z), q))
print(f"blender: {len(rows)} frames compared; largest joint distance {worst * 1000:.3f} mm")
sys.exit(0 if worst < 0.005 else 1)
