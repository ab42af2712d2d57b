voxcap_add_module(plot
  SOURCES src/line_plot.cpp src/pose_overlay.cpp
  DEPS voxcap::core voxcap::io opencv_core opencv_imgproc opencv_imgcodecs)
