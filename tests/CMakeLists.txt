# One test file per unit, mirroring modules/. `voxcap_add_test(NAME DEPS ...)` builds NAME_test.cpp.
add_library(voxcap_test_main STATIC support/catch_main.cpp)
target_link_libraries(voxcap_test_main PUBLIC Catch2::Catch2)

# Shared test support: synthetic cameras and scenes with exact ground truth, temporary folders.
add_library(voxcap_testing STATIC support/scene.cpp support/poses.cpp)
target_include_directories(voxcap_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(voxcap_testing PUBLIC voxcap::io opencv_imgproc)
target_compile_definitions(voxcap_testing PRIVATE
  VOXCAP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}" VOXCAP_SHARED_DIR_DEFAULT="${VOXCAP_SHARED_DIR}")

# The generator's body rendered, carved and classified (for the init and tracking tests).
add_library(voxcap_testing_carved STATIC support/carved_body.cpp)
target_include_directories(voxcap_testing_carved PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(voxcap_testing_carved PUBLIC voxcap_testing voxcap::synth voxcap::carving voxcap::voxel_classes voxcap::pipeline)

voxcap_add_test(camera DEPS opencv_calib3d)
voxcap_add_test(voxel_grid)
voxcap_add_test(skeleton)
voxcap_add_test(body_model)
voxcap_add_test(principal_axis)
voxcap_add_test(rig_io)
voxcap_add_test(joints_csv)
voxcap_add_test(dataset)
voxcap_add_test(cloud_io)
voxcap_add_test(pose_error DEPS voxcap::eval)
voxcap_add_test(options DEPS voxcap::pipeline)
voxcap_add_test(pipeline DEPS voxcap_builtin_stages voxcap::fitting yaml-cpp)
voxcap_add_test(runner DEPS voxcap_builtin_stages)
voxcap_add_test(cli DEPS voxcap::joint_map)
add_dependencies(test_cli voxcap)
target_compile_definitions(test_cli PRIVATE VOXCAP_BIN="$<TARGET_FILE:voxcap>")
voxcap_add_test(carving DEPS voxcap::carving voxcap_builtin_stages opencv_calib3d)

# The readers the fuzz targets exercise, and the corpus regression test that runs them in CI.
add_library(voxcap_fuzz_parsers STATIC fuzz/parsers.cpp)
target_include_directories(voxcap_fuzz_parsers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxcap_fuzz_parsers PUBLIC voxcap::io voxcap::motion voxcap::pipeline voxcap::batch)
voxcap_add_test(fuzz_regression DEPS voxcap_fuzz_parsers voxcap::exports)
if(VOXCAP_FUZZ)
  foreach(target rig bvh joints_csv pipeline manifest)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE voxcap_fuzz_parsers)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
voxcap_add_test(voxel_classes DEPS voxcap::voxel_classes)
voxcap_add_test(voxel_graph DEPS voxcap::detection)
voxcap_add_test(extremities DEPS voxcap::detection voxcap::init voxcap_testing_carved voxcap::motion)
voxcap_add_test(pose_smoother DEPS voxcap::smoothing voxcap::motion)
voxcap_add_test(detection_init DEPS voxcap::init voxcap::eval voxcap_testing_carved voxcap_builtin_stages)

# Benchmarks (scripts/bench_*.sh run them); they reuse the synthetic scenes above.
add_executable(bench_carve ${PROJECT_SOURCE_DIR}/scripts/bench/bench_carve.cpp)
target_link_libraries(bench_carve PRIVATE voxcap_testing voxcap::carving voxcap::voxel_classes)
set_target_properties(bench_carve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
voxcap_add_test(bvh DEPS voxcap::motion)
voxcap_add_test(procedural_motion DEPS voxcap::motion)
voxcap_add_test(synth DEPS voxcap::synth opencv_imgproc opencv_imgcodecs)
voxcap_add_test(synth_makehuman DEPS voxcap::synth)
voxcap_add_test(exports DEPS voxcap::exports voxcap::motion)
voxcap_add_test(report DEPS voxcap_builtin_stages voxcap::report voxcap::plot voxcap::synth opencv_videoio)
voxcap_add_test(batch DEPS voxcap::batch)
voxcap_add_test(viewer_page DEPS voxcap::report voxcap::motion voxcap::synth nlohmann_json::nlohmann_json)
voxcap_add_test(tracking DEPS voxcap::tracking voxcap::motion)
voxcap_add_test(fitting DEPS voxcap::fitting voxcap::motion voxcap::eval)
voxcap_add_test(arm_prior DEPS voxcap::fitting voxcap::motion)
voxcap_add_test(init DEPS voxcap::init voxcap::synth voxcap::eval voxcap_testing_carved voxcap_builtin_stages)
voxcap_add_test(init_checks DEPS voxcap::init voxcap::tracking voxcap_testing_carved voxcap_builtin_stages spdlog::spdlog)
voxcap_add_test(subject_model DEPS voxcap::tracking voxcap::motion voxcap::synth voxcap_testing_carved)
voxcap_add_test(track_sequence DEPS voxcap_builtin_stages voxcap::tracking voxcap::synth voxcap::eval voxcap_testing_carved spdlog::spdlog)
voxcap_add_test(silhouette DEPS voxcap_builtin_stages voxcap::silhouette voxcap::synth opencv_imgcodecs)
voxcap_add_test(view_consistency DEPS voxcap::silhouette opencv_imgproc)
voxcap_add_test(colour_decision DEPS voxcap::silhouette opencv_imgproc)
voxcap_add_test(background_estimate DEPS voxcap::silhouette voxcap::synth opencv_imgproc opencv_imgcodecs)
voxcap_add_test(mask_score DEPS voxcap::silhouette voxcap::synth opencv_imgcodecs opencv_imgproc)
voxcap_add_test(synth_scene DEPS voxcap::synth voxcap::silhouette opencv_imgproc)
voxcap_add_test(importers DEPS voxcap::importers voxcap::synth opencv_imgcodecs opencv_videoio)
voxcap_add_test(rig_formats DEPS voxcap::rig_formats opencv_calib3d)
voxcap_add_test(calib DEPS voxcap::calib voxcap::synth opencv_imgcodecs)
voxcap_add_test(joint_offsets DEPS voxcap::joint_map voxcap::motion voxcap_builtin_stages)
voxcap_add_test(joint_regressor DEPS voxcap::joint_map voxcap::motion voxcap_builtin_stages)

# The library as another program uses it: installed, found with find_package(voxcap), the example
# built and run against the install alone.
add_test(NAME install_and_build_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# The report's 3D view in headless Chromium (skips, exit 77, without Chromium or three.js).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME report_viewer_in_chromium
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_viewer_test.py
            $<TARGET_FILE:voxcap> ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_viewer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "python3 not found: the report's browser test is left out")
endif()

# The Slurm job array's scripts, run task by task without a cluster.
add_test(NAME slurm_array_logic
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:voxcap> ${PROJECT_SOURCE_DIR})
