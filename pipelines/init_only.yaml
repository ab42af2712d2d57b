# The no-tracking baseline: the paper's initialisation (Sec. 3) on every frame.
- type: silhouette.load
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
- type: init.silhouette
  every_frame: true
