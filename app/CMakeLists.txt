# Everything but main() is a library, so that app/test can test it.
add_library(ge_app STATIC
  src/sample_command.cc
  src/evaluate_command.cc
  src/capture_command.cc
  src/scene_command.cc
  src/jaw_command.cc
  src/jaw_picture.cc
  src/study_command.cc
  src/optimize_command.cc
  src/optimize_report.cc
  src/stop_signal.cc
  src/study_report.cc
  src/html_report.cc
  src/stored_run.cc
  src/replay_command.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc
  src/run_report.cc
  src/progress.cc
  src/chart.cc
  src/plots.cc
  src/run_options.cc
  src/output.cc)
target_include_directories(ge_app PUBLIC src)
target_link_libraries(ge_app PUBLIC ge::pipeline ge::store CLI11::CLI11 nlohmann_json::nlohmann_json
                             PRIVATE ge::scene_capture ge::collision opencv_core opencv_imgproc opencv_imgcodecs)

target_compile_definitions(ge_app PRIVATE GE_VERSION="${PROJECT_VERSION}")

# The report page's scripts and styles, carried in the tool so that each page is one file.
set(GE_EMBEDDED_FILES
  report.css=${CMAKE_CURRENT_SOURCE_DIR}/report/report.css
  report.js=${CMAKE_CURRENT_SOURCE_DIR}/report/report.js
  three.min.js=${GE_THREE_JS_DIR}/three.min.js
  OrbitControls.js=${GE_THREE_JS_DIR}/examples/js/controls/OrbitControls.js)
set(embedded_sources ${GE_EMBEDDED_FILES})
list(TRANSFORM embedded_sources REPLACE "^[^=]*=" "")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc
          "-DFILES=${GE_EMBEDDED_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${embedded_sources} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the report's scripts and styles" VERBATIM)

add_executable(gripper-eval src/main.cc)
target_link_libraries(gripper-eval PRIVATE ge_app)
target_compile_definitions(gripper-eval PRIVATE GE_VERSION="${PROJECT_VERSION}")
# The binary lives at build/gripper-eval, as the README's commands use it.
set_target_properties(gripper-eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

ge_add_test(ge_app_test test/plots_test.cc test/progress_test.cc test/run_options_test.cc
  test/run_report_test.cc test/study_report_test.cc test/html_report_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_app_test PRIVATE ge_app opencv_core opencv_imgproc opencv_imgcodecs)
  target_include_directories(ge_app_test PRIVATE ${PROJECT_SOURCE_DIR}/core/test)
endif()
