# The default pipeline: silhouettes -> labelled shape-from-silhouette -> voxel classes ->
# initialisation from the extremities detected in the voxels, in any pose, on the first frame that
# shows the whole body -> hierarchical tracking (paper Sec. 4), its fit also started from every
# frame's detected extremities and the subject's dimensions fitted as it goes, re-initialised from
# the detection.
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
