# The default pipeline: silhouettes -> labelled shape-from-silhouette -> voxel classes ->
# initialisation from the extremities detected in the voxels, in any pose, on the first frame that
# shows the whole body -> hierarchical tracking (paper Sec. 4), its fit also started from every
# frame's detected extremities and the subject's dimensions fitted as it goes, re-initialised from
# the detection -> the joints moved to a motion-capture skeleton's joint centres.
# pipelines/paper.yaml starts from the paper's Sec. 3 instead; docs/benchmarks-wide.md measures
# both. Writes <out>/joints.csv (dataset-spec format) and <out>/run.json.
- type: silhouette.load
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
  interior_depth: 2
- type: init.silhouette
  start: detection
- type: track.hierarchical
  reinit_start: detection
  # Knees and elbows bend one way: that, in the fit's cost, tells the body from the same body
  # facing the other way, and each frame's pose is also scored turned round, the difference
  # summed over the frames (docs/method.md).
  hinge_weight: 0.001
  facing_start: true
  # Knees bend in the hips' forward plane: that tells the body's turn about its own axis, which
  # the round torso does not (docs/method.md, "The turn about the body's axis").
  knee_plane_weight: 0.01
  # The subject's dimensions fitted on every 4th frame at first, then ever more rarely.
  subject_settle: 8
  # The torso's solid reaches 12 cm below the pelvis joint, as buttocks and hips do: forearms
  # hanging beside them are no longer fitted into them (docs/method.md, "The torso below the
  # pelvis").
  torso_extension: 0.12
# The model's joints moved to the joint centres of the CMU skeletons (as the bench's MakeHuman
# bodies carry them): offsets learned by `voxcap offsets` on the 18 tune clips of
# scripts/bench_wide.sh, on MakeHuman bodies, with the articulated fit's default voxel weight
# (docs/method.md, "joint offsets" and "The voxels' weight"). Another skeleton convention needs its
# own; apply: false turns it off.
- type: pose.joint_offsets
  head: "0.0586 0.0020 0.0160"
  neck: "0.1101 -0.0053 0.0229"
  pelvis: "-0.0678 -0.0020 0.0554"
  l_shoulder: "-0.0170 0.0088 -0.0089"
  r_shoulder: "-0.0388 -0.0145 0.0039"
  l_elbow: "-0.0952 0.0394 -0.0390"
  r_elbow: "-0.0676 -0.0373 -0.0349"
  l_wrist: "-0.1170 0.0534 -0.0048"
  r_wrist: "-0.1003 -0.0525 -0.0080"
  l_hip: "-0.0706 0.0324 0.0490"
  r_hip: "-0.0653 -0.0354 0.0636"
  l_knee: "0.0408 0.0094 0.0444"
  r_knee: "0.0347 0.0006 0.0524"
  l_ankle: "-0.0527 -0.0092 -0.0606"
  r_ankle: "-0.0658 0.0071 -0.0640"
