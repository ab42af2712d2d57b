voxcap_add_module(silhouette
  SOURCES src/load_stage.cpp src/camera_gate.cpp src/background.cpp src/mask_cleanup.cpp src/extractor.cpp
          src/extract_stage.cpp src/mask_score.cpp src/view_consistency.cpp src/background_estimate.cpp
          src/colour_decision.cpp
  DEPS voxcap::pipeline opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_video spdlog::spdlog)
