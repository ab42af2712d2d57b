# One test file per unit, mirroring modules/. `voxcap_add_test(NAME DEPS ...)` builds NAME_test.cpp.
add_library(voxcap_test_main STATIC support/catch_main.cpp)
target_link_libraries(voxcap_test_main PUBLIC Catch2::Catch2)

# Shared test support: synthetic cameras and scenes with exact ground truth, temporary folders.
add_library(voxcap_testing STATIC support/scene.cpp)
target_include_directories(voxcap_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(voxcap_testing PUBLIC voxcap::io opencv_imgproc)
target_compile_definitions(voxcap_testing PRIVATE
  VOXCAP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}" VOXCAP_SHARED_DIR_DEFAULT="${VOXCAP_SHARED_DIR}")

voxcap_add_test(camera DEPS opencv_calib3d)
voxcap_add_test(skeleton)
voxcap_add_test(body_model)
voxcap_add_test(rig_io)
voxcap_add_test(joints_csv)
voxcap_add_test(dataset)
voxcap_add_test(cloud_io)
voxcap_add_test(pose_error DEPS voxcap::eval)
voxcap_add_test(options DEPS voxcap::pipeline)
voxcap_add_test(pipeline DEPS voxcap_builtin_stages)
voxcap_add_test(runner DEPS voxcap_builtin_stages)
voxcap_add_test(cli)
add_dependencies(test_cli voxcap)
target_compile_definitions(test_cli PRIVATE VOXCAP_BIN="$<TARGET_FILE:voxcap>")
voxcap_add_test(carving DEPS voxcap::carving voxcap_builtin_stages)
voxcap_add_test(voxel_classes DEPS voxcap::voxel_classes)

# Benchmarks (scripts/bench_*.sh run them); they reuse the synthetic scenes above.
add_executable(bench_carve ${PROJECT_SOURCE_DIR}/scripts/bench/bench_carve.cpp)
target_link_libraries(bench_carve PRIVATE voxcap_testing voxcap::carving voxcap::voxel_classes)
set_target_properties(bench_carve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
voxcap_add_test(bvh DEPS voxcap::motion)
voxcap_add_test(procedural_motion DEPS voxcap::motion)
voxcap_add_test(synth DEPS voxcap::synth opencv_imgproc opencv_imgcodecs)
voxcap_add_test(synth_makehuman DEPS voxcap::synth)
voxcap_add_test(tracking DEPS voxcap::tracking voxcap::motion)
voxcap_add_test(init DEPS voxcap::init voxcap::synth voxcap::eval)
voxcap_add_test(track_sequence DEPS voxcap_builtin_stages voxcap::tracking voxcap::synth voxcap::eval voxcap::voxel_classes)
