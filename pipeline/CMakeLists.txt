add_library(ge_pipeline src/sampling.cc src/evaluation.cc src/episode_writer.cc)
add_library(ge::pipeline ALIAS ge_pipeline)
target_include_directories(ge_pipeline PUBLIC include PRIVATE src)
target_link_libraries(ge_pipeline PUBLIC ge::core ge::grasp ge::planning ge::sim ge::store
                                          ge::metrics)

ge_add_test(ge_pipeline_test test/sampling_test.cc test/evaluation_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_pipeline_test PRIVATE ge::pipeline)
  target_include_directories(ge_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/core/test)
endif()
