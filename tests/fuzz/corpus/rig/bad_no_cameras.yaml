format: voxcap-dataset-1
fps: 60
cameras: []
