# Calibration tooling (Zhang intrinsics, rig extrinsics, checks, synthetic sessions): library
# voxcap_calib, used by `voxcap calibrate`. Rig files live in rigs/.
voxcap_add_module(calib
  SOURCES src/board.cpp src/board_renderer.cpp src/intrinsics.cpp src/pose_refinement.cpp src/rig_calibration.cpp
          src/session.cpp src/rig_check.cpp src/synthetic_session.cpp
  DEPS voxcap::core opencv_core
  PRIVATE_DEPS voxcap::io opencv_aruco opencv_calib3d opencv_imgproc opencv_imgcodecs spdlog::spdlog)
