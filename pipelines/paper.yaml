# The paper's method: silhouettes -> labelled shape-from-silhouette -> voxel classes ->
# initialisation on the first usable frame from one view's 2D skeleton (paper Sec. 3; after 30
# unusable frames, a standing template) -> hierarchical tracking (Sec. 4), re-initialised by Sec. 3.
# Writes <out>/joints.csv (dataset-spec format) and <out>/run.json.
- type: silhouette.load
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
  interior_depth: 2
- type: init.silhouette
  start: paper
- type: track.hierarchical
  reinit_start: paper
  detection_seeds: false  # ours, beyond Sec. 4 (tracking/detection_seeds.h)
  subject_model: false    # ours: the initialisation's dimensions are kept, as in the paper
