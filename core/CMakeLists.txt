add_library(ge_core
  src/error.cc
  src/geometry.cc
  src/grasp.cc
  src/random.cc
  src/reference.cc
  src/parallel.cc
  src/process_pool.cc
  src/content_cache.cc
  src/polygon.cc
  src/jaw_mesh.cc
  src/gripper.cc
  src/mesh.cc
  src/mesh_io.cc
  src/file_header.cc
  src/mass_properties.cc
  src/yaml_input.cc
  src/object_model.cc
  src/gripper_file.cc
  src/occupancy_map.cc
  src/params.cc
  src/task_params.cc
  src/bin_spec.cc
  src/task_spec.cc
  src/study_input.cc
  src/study_spec.cc
  src/design_space.cc)
add_library(ge::core ALIAS ge_core)
target_include_directories(ge_core PUBLIC include PRIVATE src)
target_link_libraries(ge_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp assimp::assimp Threads::Threads)

ge_add_test(ge_core_test
  test/error_test.cc
  test/geometry_test.cc
  test/grasp_test.cc
  test/random_test.cc
  test/reference_test.cc
  test/parallel_test.cc
  test/process_pool_test.cc
  test/content_cache_test.cc
  test/polygon_test.cc
  test/jaw_mesh_test.cc
  test/mesh_test.cc
  test/mesh_io_test.cc
  test/mass_properties_test.cc
  test/object_model_test.cc
  test/gripper_file_test.cc
  test/params_test.cc
  test/task_spec_test.cc
  test/study_spec_test.cc
  test/design_space_test.cc)
if(GE_BUILD_TESTS)
  target_include_directories(ge_core_test PRIVATE src)
  target_link_libraries(ge_core_test PRIVATE ge::core)
endif()
