voxcap_add_module(pipeline
  SOURCES src/payload.cpp src/options.cpp src/stage.cpp src/registry.cpp src/pipeline.cpp
          src/dump_writer.cpp src/runner.cpp src/checkpoint.cpp
  DEPS voxcap::core voxcap::io opencv_core
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog opencv_imgcodecs)
