voxcap_add_module(importers
  SOURCES src/recording_import.cpp src/humaneva.cpp
  DEPS voxcap::core voxcap::io voxcap::silhouette
  PRIVATE_DEPS opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog)
