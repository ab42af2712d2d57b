# Helpers so that a new module or test is one line.

set(VOXCAP_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# voxcap_add_module(NAME SOURCES a.cpp b.cpp DEPS other_target ...)
# Creates library voxcap_<NAME> from modules/<NAME>/src, with modules/<NAME>/include public.
function(voxcap_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target voxcap_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
  # -fno-math-errno: no code of ours reads errno after a math call, and without it GCC keeps a
  # branch to the library beside every sqrt (so loops over them do not vectorise).
  target_compile_options(${target} PRIVATE ${VOXCAP_WARNINGS} -fno-math-errno)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  add_library(voxcap::${name} ALIAS ${target})
  voxcap_install(${target} ${name})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# voxcap_install(TARGET EXPORT_NAME): the library under the install prefix, exported as
# voxcap::EXPORT_NAME by voxcapConfig.cmake (docs/library.md).
function(voxcap_install target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT voxcapTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# voxcap_add_test(NAME DEPS voxcap::core ...)
# Builds tests/<NAME>_test.cpp into test_<NAME> and registers its Catch2 cases with CTest.
function(voxcap_add_test name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target test_${name})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cpp)
  target_compile_options(${target} PRIVATE ${VOXCAP_WARNINGS})
  target_link_libraries(${target} PRIVATE voxcap_test_main voxcap_testing ${ARG_DEPS})
  catch_discover_tests(${target}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES ENVIRONMENT "VOXCAP_SHARED_DIR=${VOXCAP_SHARED_DIR};VOXCAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
