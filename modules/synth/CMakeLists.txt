voxcap_add_module(synth
  SOURCES src/procedural_body.cpp src/renderer.cpp src/rig_presets.cpp src/noise.cpp src/generator.cpp
    src/makehuman_assets.cpp src/makehuman_pose.cpp src/mesh_renderer.cpp src/subject.cpp src/scene.cpp
  DEPS voxcap::motion voxcap::io opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
