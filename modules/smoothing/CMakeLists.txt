voxcap_add_module(smoothing
  SOURCES src/pose_smoother.cpp
  DEPS voxcap::core voxcap::io)
