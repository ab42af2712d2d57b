voxcap_add_module(fitting
  SOURCES src/distance_field.cpp src/articulated_fit.cpp
  DEPS voxcap::core)
