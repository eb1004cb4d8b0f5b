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

# The HTML report's 3-D viewer (app embeds them in every report.html): Debian's three.js.
find_path(GE_THREE_JS_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH REQUIRED)

# The Python module (python/): Debian's interpreter, which python3-dev and python3-numpy
# serve, rather than whichever python3 comes first on PATH (pyenv's, say), unless
# -DPython3_EXECUTABLE names one. Its tests run with the same interpreter.
if(GE_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 REQUIRED CONFIG)
endif()
