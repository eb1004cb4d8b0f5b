ge_add_test(ge_e2e_test sample_e2e_test.cc evaluate_e2e_test.cc study_e2e_test.cc
  capture_e2e_test.cc scan_task_test.cc fault_e2e_test.cc jaw_e2e_test.cc optimize_e2e_test.cc
  recorded_task_test.cc report_e2e_test.cc)
target_link_libraries(ge_e2e_test PRIVATE ge::pipeline ge::store ge::collision ge::planning
  ge::scene_capture nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
target_include_directories(ge_e2e_test PRIVATE ${PROJECT_SOURCE_DIR}/core/test)
target_compile_definitions(ge_e2e_test PRIVATE GE_BINARY="$<TARGET_FILE:gripper-eval>")
add_dependencies(ge_e2e_test gripper-eval)
add_subdirectory(conformance)
add_test(NAME header_dependencies COMMAND ${PROJECT_SOURCE_DIR}/tests/check_header_deps.sh)
# A real one-node Slurm cluster on loopback runs the study as a job array (needs root and
# the slurm-wlm and munge packages, which scripts/setup installs).
add_test(NAME slurm_study COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/study_slurm_test.sh
                                  $<TARGET_FILE:gripper-eval>)
set_tests_properties(slurm_study PROPERTIES TIMEOUT 300)
# The installed libraries in a project of their own: install, find_package, build, run. Its
# code compiles as ours does (the sanitizers too; the config adds their runtime).
string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
list(JOIN GE_SANITIZE_OPTIONS " " sanitize)
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
                 -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS} ${sanitize}"
                 "-DCXX_FLAGS_CONFIG=${CMAKE_CXX_FLAGS_${config}}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
