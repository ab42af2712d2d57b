%YAML:1.0
---
format: voxcap-dataset-1
fps: 60.
frame_count: 1
subject_height: 1.7500000000000000e+00
volume:
   min:
      - -1.6000000000000001e+00
      - -1.6000000000000001e+00
      - 0.
   max:
      - 1.6000000000000001e+00
      - 1.6000000000000001e+00
      - 2.2000000000000002e+00
camera