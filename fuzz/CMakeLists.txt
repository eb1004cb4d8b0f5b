# libFuzzer targets (GE_FUZZ=ON, with clang), one per reader of outside data; see
# fuzz/fuzz_readers.cc and scripts/fuzz.
set(GE_FUZZ_READERS task gripper object study space intrinsics mesh_stl mesh_obj mesh_ply cloud_pcd
    cloud_ply depth_png depth_tiff depth_exr octomap store)
foreach(reader ${GE_FUZZ_READERS})
  add_executable(ge_fuzz_${reader} fuzz_readers.cc)
  target_compile_definitions(ge_fuzz_${reader} PRIVATE GE_FUZZ_READER="${reader}")
  target_compile_options(ge_fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(ge_fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(ge_fuzz_${reader} PRIVATE ge::core ge::scene_capture ge::store ge_warnings)
endforeach()
