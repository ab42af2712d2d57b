# The report's 3D view embeds viewer/viewer.js in the library and copies three.js (Debian's
# libjs-three, pinned to r111; docs/third-party.md) beside each report.
set(VOXCAP_THREE_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 (three.min.js, examples/js/controls/OrbitControls.js) for the report's 3D view")
if(EXISTS "${VOXCAP_THREE_DIR}/three.min.js")
  file(STRINGS "${VOXCAP_THREE_DIR}/three.min.js" three_revision REGEX "REVISION *= *\"[0-9]+\""
       LIMIT_COUNT 1)
  file(SHA256 "${VOXCAP_THREE_DIR}/three.min.js" three_sha256)
  set(pinned_sha256 58adf53c787d8d845399ebf57a977fe6bc7d8b3c6b05cc09a02d373999be1e38)
  if(NOT three_revision MATCHES "\"111\"")
    message(WARNING "three.js in ${VOXCAP_THREE_DIR} is not r111 (${three_revision}); the report's "
                    "3D view is written against r111")
  elseif(NOT three_sha256 STREQUAL pinned_sha256)
    message(WARNING "three.js in ${VOXCAP_THREE_DIR} is r111 but not Debian 12's pinned copy "
                    "(docs/third-party.md); the report's 3D view may differ")
  endif()
else()
  message(STATUS "three.js not found in ${VOXCAP_THREE_DIR} (apt install libjs-three): reports "
                 "will say the 3D view is unavailable")
endif()

set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js VOXCAP_VIEWER_JS)
configure_file(src/viewer_js.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_js.cpp @ONLY)

voxcap_add_module(report
  SOURCES src/overlays.cpp src/run_report.cpp src/finish_run.cpp src/stage_plot.cpp
          src/hull_recorder.cpp src/viewer_page.cpp src/html_text.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_js.cpp
  DEPS voxcap::pipeline voxcap::eval
  PRIVATE_DEPS voxcap::plot opencv_imgproc opencv_imgcodecs opencv_videoio spdlog::spdlog
               nlohmann_json::nlohmann_json)
target_compile_definitions(voxcap_report PRIVATE VOXCAP_THREE_DIR="${VOXCAP_THREE_DIR}")
