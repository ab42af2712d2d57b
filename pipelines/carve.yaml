# Shape-from-silhouette and voxel classes; dumps the classified voxels as PCD for pcl_viewer.
- type: silhouette.load
- type: carve.sfs
  voxel_size: 0.02
- type: voxels.classify
  interior_depth: 2
  dump: true
