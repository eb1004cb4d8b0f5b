add_library(ge_grasp
  src/sampler.cc
  src/target_check.cc
  src/se3_filter.cc)
add_library(ge::grasp ALIAS ge_grasp)
target_include_directories(ge_grasp PUBLIC include PRIVATE src)
target_link_libraries(ge_grasp PUBLIC ge::core ge::collision PRIVATE nanoflann::nanoflann Threads::Threads)

ge_add_test(ge_grasp_test
  test/sampler_test.cc
  test/target_check_test.cc
  test/se3_filter_test.cc
  test/thin_plate_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_grasp_test PRIVATE ge::grasp)
endif()
