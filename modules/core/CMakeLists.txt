voxcap_add_module(core
  SOURCES src/camera.cpp src/voxel_grid.cpp src/voxel_index.cpp src/skeleton.cpp src/body_model.cpp src/state_codec.cpp src/principal_axis.cpp
  DEPS Eigen3::Eigen ${PCL_COMMON_LIBRARIES})
target_include_directories(voxcap_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
