voxcap_add_module(detection
  SOURCES src/voxel_graph.cpp src/extremities.cpp
  DEPS voxcap::core voxcap::carving)
