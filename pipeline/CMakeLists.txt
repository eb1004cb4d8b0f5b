add_library(ge_pipeline src/bin_pick.cc src/sampling.cc src/evaluation.cc src/run_json.cc
                        src/study.cc src/optimize.cc)
add_library(ge::pipeline ALIAS ge_pipeline)
target_include_directories(ge_pipeline PUBLIC include PRIVATE src)
# Planning and simulation are the pipeline's business: its headers speak core and metrics.
target_link_libraries(ge_pipeline PUBLIC ge::core ge::grasp ge::store ge::metrics
                                         nlohmann_json::nlohmann_json
                                  PRIVATE ge::collision ge::planning ge::sim NLopt::nlopt)

ge_add_test(ge_pipeline_test test/sampling_test.cc test/evaluation_test.cc test/study_test.cc
  test/bin_pick_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_pipeline_test PRIVATE ge::pipeline)
  target_include_directories(ge_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/core/test)
endif()
