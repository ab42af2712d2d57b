# The default pipeline: silhouettes -> labelled shape-from-silhouette -> voxel classes ->
# initialisation on the first usable frame (paper Sec. 3) -> hierarchical tracking (Sec. 4).
# Writes <out>/joints.csv (dataset-spec format) and <out>/run.json.
- type: silhouette.load
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
  interior_depth: 2
- type: init.silhouette
- type: track.hierarchical
