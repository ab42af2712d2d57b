voxcap_add_module(carving
  SOURCES src/lookup_table.cpp src/carver.cpp src/sfs_stage.cpp src/components.cpp
  DEPS voxcap::pipeline opencv_core
  PRIVATE_DEPS opencv_imgproc spdlog::spdlog)
