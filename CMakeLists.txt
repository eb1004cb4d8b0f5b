cmake_minimum_required(VERSION 3.22)
project(gripper_eval VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GE_WERROR "Treat compiler warnings as errors" OFF)
option(GE_BUILD_TESTS "Build the tests" ON)
option(GE_BUILD_BENCH "Build the benchmarks" ON)
option(GE_BUILD_PYTHON "Build the Python module (python/, needs pybind11-dev)" ON)
# The module is a shared object that takes in the static libraries whole.
if(GE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# The warnings our own targets compile with (the packages' headers are system headers).
# -Wconversion in the libraries and the tool, but not where doubles become Bullet's
# single-precision floats at every call, by design (sim/, bench/), nor in the tests.
add_library(ge_warnings INTERFACE)
target_compile_options(ge_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                             $<$<BOOL:${GE_WERROR}>:-Werror>)
add_library(ge_strict_warnings INTERFACE)
# Clang's -Wconversion also warns of every signed index into a vector; GCC's does not.
target_compile_options(ge_strict_warnings INTERFACE -Wconversion
                                                    $<$<CXX_COMPILER_ID:Clang>:-Wno-sign-conversion>)
target_link_libraries(ge_strict_warnings INTERFACE ge_warnings)
set(GE_FLOAT_BOUNDARY_DIRS sim bench)

include(cmake/Dependencies.cmake)

# Sanitizers for every target of the build (give it its own build folder): address,undefined
# or thread. A report stops the program (no recovery), so a test that trips one fails.
set(GE_SANITIZE "" CACHE STRING "Sanitizers: address,undefined or thread (empty: none)")
if(GE_SANITIZE)
  set(GE_SANITIZE_OPTIONS -fsanitize=${GE_SANITIZE} -fno-omit-frame-pointer
                          -fno-sanitize-recover=all)
  add_compile_options(${GE_SANITIZE_OPTIONS})
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and frees with its own
  # scheme; the system's PCL was built trusting it. Keep one scheme, or a cloud that PCL
  # allocated is freed by our code at the wrong address.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=${GE_SANITIZE})
endif()
# The libFuzzer targets in fuzz/ (clang only); every library then carries the fuzzer's
# coverage instrumentation.
option(GE_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(GE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GE_FUZZ=ON needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(GE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Each module: include/ is PUBLIC, src/ PRIVATE, test/ beside it.
function(ge_add_test name)
  if(GE_BUILD_TESTS)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE GTest::gmock GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE GE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(grasp)
add_subdirectory(metrics)
add_subdirectory(store)
add_subdirectory(sim)
add_subdirectory(planning)
add_subdirectory(scene_capture)
add_subdirectory(pipeline)
add_subdirectory(app)
if(GE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(GE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every target of ours gets its warnings here, in one place (in the build only: the
# installed libraries' users choose their own).
get_property(ge_dirs DIRECTORY PROPERTY SUBDIRECTORIES)
foreach(dir ${ge_dirs})
  get_filename_component(name ${dir} NAME)
  set(warnings ge_strict_warnings)
  if(name IN_LIST GE_FLOAT_BOUNDARY_DIRS)
    set(warnings ge_warnings)
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(target MATCHES "_test$")
      target_link_libraries(${target} PRIVATE ge_warnings)
    elseif(NOT type STREQUAL "INTERFACE_LIBRARY")
      target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${warnings}>)
    endif()
  endforeach()
endforeach()

include(cmake/Install.cmake)
