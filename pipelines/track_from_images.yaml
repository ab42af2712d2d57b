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
  # The torso's solid reaches 12 cm below the pelvis joint, as buttocks and hips do: forearms
  # hanging beside them are no longer fitted into them (docs/method.md, "The torso below the
  # pelvis").
  torso_extension: 0.12
  # The floor holds the legs up, as in the initial fit: below it there can be no voxels, and a
  # leg sunk through it to explain a foot or a floor shadow cost nothing. With it the voxels weigh
  # half the fit's default (docs/method.md, "The floor in tracking").
  floor: true
  voxel_weight: 0.15
  # Arms held near the body fit the hull's phantom volume beside the chest as well as their own
  # voxels: the cost then takes each arm's distance to the nearest arm pose of real motion (the
  # bench's tune clips only; scripts/build_arm_prior.sh), capped so that an unseen pose is not
  # pulled (docs/method.md, "The arms' pose prior").
  arm_prior: arm_poses.csv
  arm_prior_weight: 3.0e-4
  # One more start with both arms hanging along the torso: arms held against the body leave no
  # hands to detect, and the seeds then reach for other bumps of the trunk or nothing
  # (docs/method.md, "Hanging arms").
  hanging_start: true
  # A raised arm lifts its shoulder (the clavicle and scapula turn with it); the model's shoulders
  # slide along the torso against a spring towards their rest (docs/method.md, "The shoulder's
  # rise").
  shoulder_slide_weight: 0.01
# The model's joints moved to the joint centres of the CMU skeletons (as the bench's MakeHuman
# bodies carry them): offsets learned by `voxcap offsets` on the 18 tune clips of
# scripts/bench_wide.sh, on MakeHuman bodies, with the tracking settings above (docs/method.md,
# "joint offsets" and "The floor in tracking"). Another skeleton convention needs its own; apply:
# false turns it off.
- type: pose.joint_offsets
  head: "0.0703 0.0020 0.0154"
  neck: "0.1136 -0.0068 0.0254"
  pelvis: "-0.0699 -0.0018 0.0545"
  l_shoulder: "-0.0115 0.0056 -0.0080"
  r_shoulder: "-0.0385 -0.0151 0.0067"
  l_elbow: "-0.0987 0.0390 -0.0396"
  r_elbow: "-0.0666 -0.0349 -0.0346"
  l_wrist: "-0.1166 0.0504 -0.0044"
  r_wrist: "-0.0987 -0.0462 -0.0079"
  l_hip: "-0.0716 0.0323 0.0483"
  r_hip: "-0.0676 -0.0349 0.0623"
  l_knee: "0.0486 0.0075 0.0480"
  r_knee: "0.0394 0.0009 0.0543"
  l_ankle: "-0.0408 -0.0085 -0.0637"
  r_ankle: "-0.0551 0.0085 -0.0663"
  # Then offsets that follow the pose (a raised arm lifts the shoulder, a bent trunk moves the
  # neck), learned on the same tune clips by scripts/learn_joint_regressor.sh (docs/method.md,
  # "Offsets that follow the pose"); empty: none.
  regressor: joint_regressor.csv
