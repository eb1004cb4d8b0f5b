add_library(ge_sim src/bin_fill.cc src/grasp_sim.cc src/bullet_shapes.cc src/episode_world.cc
  src/episode_monitor.cc src/episode_phases.cc src/verdict.cc src/convex_decomposition.cc
  src/hull_math.cc src/hull_contact.cc src/hacd_clusters.cc src/voxel_boxes.cc)
add_library(ge::sim ALIAS ge_sim)
target_include_directories(ge_sim PUBLIC include PRIVATE src)
target_link_libraries(ge_sim PUBLIC ge::core PRIVATE ge_bullet Threads::Threads)

ge_add_test(ge_sim_test test/grasp_sim_test.cc test/convex_decomposition_test.cc
  test/voxel_boxes_test.cc test/verdict_test.cc test/thin_plate_grasp_test.cc test/episode_phases_test.cc
  test/hull_contact_test.cc test/bin_fill_test.cc)
if(GE_BUILD_TESTS)
  target_include_directories(ge_sim_test PRIVATE src)
  target_link_libraries(ge_sim_test PRIVATE ge::sim ge::metrics ge_bullet)
endif()
