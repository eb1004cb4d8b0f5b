# The engine conformance suite (issue 18). It reaches the episode's Bullet world through
# sim's private headers, as sim's own tests do.
add_library(ge_conformance_engines STATIC engines.cc)
target_include_directories(ge_conformance_engines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/sim/src)
target_link_libraries(ge_conformance_engines PUBLIC ge::sim ge::grasp ge::planning
  ge::collision ge_bullet)

ge_add_test(ge_conformance_test conformance_test.cc)
target_link_libraries(ge_conformance_test PRIVATE ge_conformance_engines ge::scene_capture)

# The disagreement rate on the reference scenes' targets: a measurement that takes minutes,
# run by hand (see blocked_rate.cc), not a test.
add_executable(ge_conformance_rate blocked_rate.cc)
target_link_libraries(ge_conformance_rate PRIVATE ge_conformance_engines ge::pipeline
  ge::scene_capture)
