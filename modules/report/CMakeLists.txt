voxcap_add_module(report
  SOURCES src/overlays.cpp src/run_report.cpp src/finish_run.cpp src/stage_plot.cpp
  DEPS voxcap::pipeline voxcap::eval
  PRIVATE_DEPS voxcap::plot opencv_imgproc opencv_imgcodecs opencv_videoio spdlog::spdlog)
