voxcap_add_module(detection
  SOURCES src/voxel_graph.cpp src/extremities.cpp src/detection_csv.cpp
  DEPS voxcap::core voxcap::carving)
