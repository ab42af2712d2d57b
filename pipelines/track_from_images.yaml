# The default pipeline for recordings without masks: silhouettes extracted from the colour frames
# (silhouette.extract: background.png, else a background estimated from the capture when the rig
# has a volume, its undecided pixels decided by each frame's colours), then every stage as
# track.yaml has it, with its options (a test keeps them equal): labelled shape-from-silhouette,
# voxel classes, the detection start, hierarchical tracking (Sec. 4), the joints moved to a
# motion-capture skeleton's joint centres.
# The other cameras decide the shadows that no texture confirms (docs/method.md, "silhouettes from
# colour frames": IoU 0.69 -> 0.80 over the seven cases of scripts/bench_silhouettes.sh).
- type: silhouette.extract
  consistency: true
  # A shadow lies on a surface: a doubted pixel whose ray meets the floor where the other cameras
  # see shadow stays a shadow; and, against background.png, the clean-up closes before it opens,
  # joining the fragments a shirt of the room's colour leaves (docs/method.md, "A shirt of the
  # wall's colour").
  consistency_floor_shadows: true
  close_first: true
  # Against background.png, the parts of a mask the clean-up would drop (a leg a gap cut off) are
  # kept where the other cameras see the subject along their rays (docs/method.md, "Components
  # the other views keep").
  consistency_components: true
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
# The model's joints moved to the joint centres of the CMU skeletons (as the bench's MakeHuman
# bodies carry them): offsets learned by `voxcap offsets` on the tune half of scripts/bench_wide.sh
# (docs/method.md, "joint offsets"). Another skeleton convention needs its own; apply: false turns
# it off.
- type: pose.joint_offsets
  head: "0.0449 0.0009 0.0149"
  neck: "0.1088 -0.0042 0.0160"
  pelvis: "-0.0275 0.0004 0.0414"
  l_shoulder: "-0.0070 0.0047 0.0074"
  r_shoulder: "-0.0258 -0.0101 0.0022"
  l_elbow: "-0.0954 0.0361 -0.0355"
  r_elbow: "-0.0760 -0.0354 -0.0320"
  l_wrist: "-0.1248 0.0551 -0.0055"
  r_wrist: "-0.1094 -0.0550 -0.0082"
  l_hip: "-0.0272 0.0399 0.0396"
  r_hip: "-0.0247 -0.0388 0.0458"
  l_knee: "0.0136 0.0084 0.0289"
  r_knee: "0.0127 -0.0071 0.0406"
  l_ankle: "-0.0437 -0.0049 -0.0573"
  r_ankle: "-0.0510 0.0066 -0.0602"
