add_library(ge_collision src/collision_world.cc src/ray_caster.cc src/gripper_geometry.cc
  src/solid_world.cc)
add_library(ge::collision ALIAS ge_collision)
target_include_directories(ge_collision PUBLIC include PRIVATE src)
target_link_libraries(ge_collision PUBLIC ge::core PRIVATE fcl octomap)

ge_add_test(ge_collision_test test/collision_world_test.cc test/ray_caster_test.cc
  test/gripper_geometry_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_collision_test PRIVATE ge::collision Threads::Threads)
endif()
