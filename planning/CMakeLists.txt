add_library(ge_planning src/approach_planner.cc)
add_library(ge::planning ALIAS ge_planning)
target_include_directories(ge_planning PUBLIC include PRIVATE src)
target_link_libraries(ge_planning PUBLIC ge::core PRIVATE ge::collision ge_ompl)

ge_add_test(ge_planning_test test/approach_planner_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_planning_test PRIVATE ge::planning Threads::Threads)
endif()
