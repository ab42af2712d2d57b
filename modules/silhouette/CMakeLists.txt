voxcap_add_module(silhouette
  SOURCES src/load_stage.cpp
  DEPS voxcap::pipeline
  PRIVATE_DEPS opencv_imgproc spdlog::spdlog)
