# The default pipeline for recordings without masks: silhouettes extracted from the colour frames
# (silhouette.extract: background.png or a median of frames), then as track.yaml: labelled
# shape-from-silhouette, voxel classes, initialisation (paper Sec. 3), hierarchical tracking (Sec. 4).
- type: silhouette.extract
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
  interior_depth: 2
- type: init.silhouette
- type: track.hierarchical
