voxcap_add_module(joint_map
  SOURCES src/joint_offsets.cpp src/joint_offsets_stage.cpp src/joint_regressor.cpp
  DEPS voxcap::core voxcap::io voxcap::pipeline)
