# Builds the examples against an installed voxcap (cmake --install build --prefix PREFIX):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
# C as in voxcap's own build: Debian's PCL config pulls in VTK, whose targets need MPI::MPI_C.
project(voxcap_examples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(voxcap REQUIRED)
add_executable(track_dataset track_dataset.cpp)
target_link_libraries(track_dataset PRIVATE voxcap::builtin_stages)
