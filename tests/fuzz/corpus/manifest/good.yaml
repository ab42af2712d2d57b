pipeline: pipelines/track.yaml
overrides: [--carve.sfs.voxel_size=0.03]
takes:
  - dataset: s01/walk
  - dataset: s01/jog
    name: jog
    frames: "0:300"
    overrides: [--track.hierarchical.icp_iterations=5]
