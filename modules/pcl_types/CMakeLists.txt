voxcap_add_module(pcl_types
  SOURCES src/pcl_instantiations.cpp
  DEPS voxcap::core ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_FILTERS_LIBRARIES}
  PRIVATE_DEPS FLANN::FLANN)
