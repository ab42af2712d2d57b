voxcap_add_module(voxel_classes
  SOURCES src/voxel_classifier.cpp src/classify_stage.cpp src/pcl_instantiations.cpp
  DEPS voxcap::pipeline ${PCL_FILTERS_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
  PRIVATE_DEPS FLANN::FLANN)
