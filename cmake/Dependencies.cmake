# Every external package is found here, once. Debian 12's -dev packages only.
macro(ge_find_dependency)
  find_package(${ARGN} REQUIRED)
endmacro()
include(${CMAKE_CURRENT_LIST_DIR}/LibraryDependencies.cmake)

find_package(CLI11 REQUIRED)
if(GE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

