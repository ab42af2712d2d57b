voxcap_add_module(init
  SOURCES src/skeleton2d.cpp src/region_model.cpp src/sides.cpp src/pose3d.cpp src/initializer.cpp src/body_fit.cpp src/template_init.cpp src/init_checks.cpp src/init_attempt.cpp src/init_stage.cpp src/detection_init.cpp
  DEPS voxcap::carving voxcap::detection voxcap::fitting voxcap::motion voxcap::pipeline opencv_imgproc
  PRIVATE_DEPS voxcap::io opencv_imgcodecs spdlog::spdlog)
