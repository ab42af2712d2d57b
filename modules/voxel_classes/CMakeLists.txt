voxcap_add_module(voxel_classes
  SOURCES src/voxel_classifier.cpp src/classify_stage.cpp
  DEPS voxcap::pipeline voxcap::pcl_types)
