voxcap_add_module(batch
  SOURCES src/manifest.cpp src/take_record.cpp src/batch_summary.cpp src/batch_runner.cpp
  DEPS voxcap::pipeline voxcap::io
  PRIVATE_DEPS voxcap::report yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
