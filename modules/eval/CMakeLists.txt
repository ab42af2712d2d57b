voxcap_add_module(eval
  SOURCES src/pose_error.cpp
  DEPS voxcap::io
  PRIVATE_DEPS voxcap::plot nlohmann_json::nlohmann_json)
