voxcap_add_module(motion
  SOURCES src/bvh.cpp src/motion.cpp src/procedural_motion.cpp
  DEPS voxcap::core)
