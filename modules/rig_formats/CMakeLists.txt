# Calibration files of neighbouring tools read into a Rig and written from one (`voxcap rig
# import/export`).
voxcap_add_module(rig_formats
  SOURCES src/toml_subset.cpp src/pose2sim_calib.cpp src/easymocap_calib.cpp src/opencv_calib.cpp
          src/opencv_yaml.cpp src/humaneva_calib.cpp src/rig_formats.cpp
  DEPS voxcap::core
  PRIVATE_DEPS voxcap::io voxcap::importers yaml-cpp opencv_core spdlog::spdlog)
