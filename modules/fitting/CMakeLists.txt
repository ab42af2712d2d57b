voxcap_add_module(fitting
  SOURCES src/distance_field.cpp src/articulated_fit.cpp src/silhouette_rays.cpp
    src/subject_model.cpp src/arm_prior.cpp
  DEPS voxcap::core opencv_core FLANN::FLANN)
