# The stage registry every front end shares, and the `voxcap` command.
add_library(voxcap_builtin_stages STATIC runner/builtin_stages.cpp)
target_include_directories(voxcap_builtin_stages PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/runner>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/voxcap>)
voxcap_install(voxcap_builtin_stages builtin_stages)
install(FILES runner/builtin_stages.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/voxcap)
target_compile_options(voxcap_builtin_stages PRIVATE ${VOXCAP_WARNINGS})
target_link_libraries(voxcap_builtin_stages PUBLIC voxcap::pipeline PRIVATE voxcap::silhouette voxcap::carving voxcap::voxel_classes voxcap::init voxcap::tracking voxcap::joint_map voxcap::exports voxcap::report)

add_executable(voxcap runner/main.cpp runner/commands.cpp runner/import_commands.cpp runner/calibrate_commands.cpp runner/rig_commands.cpp runner/batch_commands.cpp)
target_compile_options(voxcap PRIVATE ${VOXCAP_WARNINGS})
target_link_libraries(voxcap PRIVATE voxcap_builtin_stages voxcap::eval voxcap::silhouette voxcap::smoothing voxcap::joint_map voxcap::fitting voxcap::report voxcap::synth voxcap::importers voxcap::rig_formats voxcap::calib voxcap::batch CLI11::CLI11 spdlog::spdlog)
set_target_properties(voxcap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS voxcap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
