voxcap_add_module(io
  SOURCES src/atomic_file.cpp src/rig_io.cpp src/joints_csv.cpp src/dataset.cpp src/cloud_io.cpp src/frame_source.cpp
          src/yaml_text.cpp src/number_text.cpp
  DEPS voxcap::core opencv_core opencv_imgcodecs yaml-cpp
  PRIVATE_DEPS ${PCL_IO_LIBRARIES} opencv_imgproc opencv_videoio)
