voxcap_add_module(tracking
  SOURCES src/head_tracker.cpp src/torso_tracker.cpp src/voxel_labelling.cpp src/voxel_lattice.cpp src/limb_icp.cpp src/segment_count.cpp src/limb_search.cpp src/global_fit.cpp
          src/joint_limits.cpp src/detection_seeds.cpp src/tracker.cpp src/track_stage.cpp
  DEPS voxcap::init voxcap::detection voxcap::fitting voxcap::pipeline voxcap::pcl_types ${PCL_REGISTRATION_LIBRARIES}
  PRIVATE_DEPS voxcap::io voxcap::plot opencv_imgproc opencv_imgcodecs spdlog::spdlog FLANN::FLANN)
