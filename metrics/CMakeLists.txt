add_library(ge_metrics
  src/wrench_quality.cc
  src/gripper_metrics.cc
  src/study_statistics.cc
  src/jaw_indices.cc
  src/combined_quality.cc
  src/robustness.cc)
add_library(ge::metrics ALIAS ge_metrics)
target_include_directories(ge_metrics PUBLIC include PRIVATE src)
target_link_libraries(ge_metrics PUBLIC ge::core PRIVATE Qhull::qhullcpp Qhull::qhull_r)

ge_add_test(ge_metrics_test
  test/wrench_quality_test.cc
  test/gripper_metrics_test.cc
  test/study_statistics_test.cc
  test/jaw_indices_test.cc
  test/combined_quality_test.cc
  test/robustness_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_metrics_test PRIVATE ge::metrics)
endif()
