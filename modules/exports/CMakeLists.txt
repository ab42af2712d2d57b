voxcap_add_module(exports
  SOURCES src/bvh_export.cpp src/trc_export.cpp src/poses_json.cpp src/pose_sinks.cpp
  DEPS voxcap::io voxcap::pipeline
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
