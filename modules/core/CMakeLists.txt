voxcap_add_module(core
  SOURCES src/camera.cpp src/voxel_grid.cpp src/voxel_index.cpp src/skeleton.cpp src/body_model.cpp src/state_codec.cpp src/principal_axis.cpp
    src/limb_reach.cpp src/parallel.cpp
  DEPS Eigen3::Eigen TBB::tbb ${PCL_COMMON_LIBRARIES})
target_include_directories(voxcap_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
