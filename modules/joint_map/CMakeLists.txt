voxcap_add_module(joint_map
  SOURCES src/joint_offsets.cpp src/joint_offsets_stage.cpp
  DEPS voxcap::core voxcap::io voxcap::pipeline)
