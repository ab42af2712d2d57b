voxcap_add_module(plot
  SOURCES src/line_plot.cpp
  DEPS voxcap::io opencv_core opencv_imgproc opencv_imgcodecs)
