cmake_minimum_required(VERSION 3.16)
# C must be enabled: Debian's PCL config pulls in VTK, whose targets need MPI::MPI_C.
project(voxcap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VOXCAP_BUILD_TESTS "Build the Catch2 unit tests" ON)
option(VOXCAP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VOXCAP_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

if(VOXCAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VOXCAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOXCAP_FUZZ needs clang (CXX=clang++); scripts/fuzz.sh sets it up")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(VoxcapHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d video videoio aruco)
find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree octree filters registration)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)

# Where the read-only shared material (paper, spec, CMU mocap, MakeHuman body) lives.
set(VOXCAP_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Path to the shared data folder")

add_subdirectory(modules)
add_subdirectory(calib)
add_subdirectory(pipelines)

# `cmake --install`: headers, libraries, the voxcap command, and voxcapConfig.cmake so that
# find_package(voxcap) gives the voxcap::<module> targets (docs/library.md).
include(CMakePackageConfigHelpers)
set(VOXCAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/voxcap)
install(EXPORT voxcapTargets NAMESPACE voxcap:: DESTINATION ${VOXCAP_CMAKE_DIR})
configure_package_config_file(cmake/voxcapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/voxcapConfig.cmake INSTALL_DESTINATION ${VOXCAP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/voxcapConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voxcapConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/voxcapConfigVersion.cmake DESTINATION ${VOXCAP_CMAKE_DIR})

if(VOXCAP_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(tests)
endif()
