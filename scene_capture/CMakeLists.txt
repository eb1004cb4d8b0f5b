# PCL is compiled into three TUs only (read_scan.cc: io; pcl_stages.cc: filters, segmentation;
# register_mesh.cc: features, registration).
add_library(ge_scene_capture
  src/read_scan.cc
  src/pcd.cc
  src/image_header.cc
  src/pcl_stages.cc
  src/register_mesh.cc
  src/part_removal.cc
  src/capture.cc
  src/scene_map.cc
  src/locate.cc
  src/resolve_map.cc)
add_library(ge::scene_capture ALIAS ge_scene_capture)
# GCC 12 takes Eigen's 4-float packet loads of a Vector3f, inlined from PCL's rigid-transform
# estimators, for reads past the vector (a false -Warray-bounds).
set_source_files_properties(src/register_mesh.cc PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
target_include_directories(ge_scene_capture PUBLIC include PRIVATE src)
target_include_directories(ge_scene_capture SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ge_scene_capture PUBLIC ge::core
  PRIVATE ge::collision octomap pcl_common pcl_io pcl_filters pcl_sample_consensus
          pcl_segmentation pcl_kdtree pcl_search pcl_features pcl_registration
          opencv_core opencv_imgcodecs)

ge_add_test(ge_scene_capture_test
  test/test_scenes.cc
  test/read_scan_test.cc
  test/capture_test.cc
  test/depth_round_trip_test.cc
  test/part_removal_test.cc
  test/scene_map_test.cc
  test/resolve_map_test.cc
  test/locate_test.cc
  test/register_mesh_test.cc)
if(GE_BUILD_TESTS)
  target_include_directories(ge_scene_capture_test PRIVATE src test)
  target_include_directories(ge_scene_capture_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(ge_scene_capture_test PRIVATE ge::scene_capture ge::collision
                        pcl_common pcl_io opencv_core opencv_imgcodecs)
endif()
