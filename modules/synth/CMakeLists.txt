voxcap_add_module(synth
  SOURCES src/procedural_body.cpp src/renderer.cpp src/rig_presets.cpp src/noise.cpp src/generator.cpp
  DEPS voxcap::motion voxcap::io opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
