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
# scripts/bench_wide.sh, on MakeHuman bodies (docs/method.md, "joint offsets" and "The torso below
# the pelvis"). Another skeleton convention needs its own; apply: false turns it off.
- type: pose.joint_offsets
  head: "0.0444 0.0014 0.0174"
  neck: "0.1035 -0.0055 0.0201"
  pelvis: "-0.0570 -0.0003 0.0563"
  l_shoulder: "-0.0203 0.0087 -0.0089"
  r_shoulder: "-0.0425 -0.0139 0.0010"
  l_elbow: "-0.1070 0.0418 -0.0419"
  r_elbow: "-0.0764 -0.0403 -0.0349"
  l_wrist: "-0.1278 0.0581 -0.0044"
  r_wrist: "-0.1091 -0.0603 -0.0092"
  l_hip: "-0.0581 0.0339 0.0499"
  r_hip: "-0.0541 -0.0356 0.0655"
  l_knee: "0.0335 0.0111 0.0336"
  r_knee: "0.0277 -0.0011 0.0472"
  l_ankle: "-0.0465 -0.0082 -0.0595"
  r_ankle: "-0.0606 0.0028 -0.0607"
