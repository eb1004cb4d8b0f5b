# `cmake --install`: the tool, the modules' static libraries and public headers, and a
# package config, so that another project can find_package(gripper_eval) and link ge::pipeline.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gripper_eval)
set(GE_EXPORTED_MODULES core collision grasp metrics store sim planning scene_capture pipeline)
set(exported)
foreach(module ${GE_EXPORTED_MODULES})
  set(target ge_${module})
  list(APPEND exported ${target})
  # ge::<module>, as the aliases the project links.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module})
  # Each module names its include/ in the source tree, which is the build tree's only;
  # installed, the headers are under include/ (INCLUDES DESTINATION below).
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  list(TRANSFORM dirs REPLACE "^(.+)$" "$<BUILD_INTERFACE:\\1>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${dirs}")
  install(DIRECTORY ${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(GE_SANITIZE)
  # Instrumented archives need the sanitizers' runtime where they are linked, and Eigen's
  # allocation scheme of the build (see GE_SANITIZE) in every file that includes our headers.
  target_compile_definitions(ge_core INTERFACE $<INSTALL_INTERFACE:EIGEN_MALLOC_ALREADY_ALIGNED=1>)
  target_link_options(ge_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=${GE_SANITIZE}>)
endif()

install(TARGETS gripper-eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${exported} EXPORT gripper_evalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gripper_evalTargets NAMESPACE ge:: DESTINATION ${GE_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/gripper_evalConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gripper_evalConfig.cmake
                              INSTALL_DESTINATION ${GE_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gripper_evalConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gripper_evalConfig.cmake
              ${PROJECT_BINARY_DIR}/gripper_evalConfigVersion.cmake
              cmake/LibraryDependencies.cmake
        DESTINATION ${GE_INSTALL_CMAKEDIR})
