# Every external package is found here, once. Debian 12's -dev packages only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(Qhull REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt 2.7 REQUIRED)
if(GE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Bullet ships variables only (CMake's own FindBullet): wrap them in one imported target.
# The single-precision libraries; never mix in the -float64 ones.
find_package(Bullet REQUIRED)
find_library(GE_HACD_LIBRARY NAMES HACD REQUIRED)
add_library(ge_bullet INTERFACE IMPORTED)
target_include_directories(ge_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS}
                                                     ${BULLET_INCLUDE_DIRS}/HACD)
target_link_libraries(ge_bullet INTERFACE ${GE_HACD_LIBRARY} ${BULLET_LIBRARIES})

# The study's plots (app) and depth images (scene_capture).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# OMPL's config gives variables only: wrap them in one imported target (planning links it
# PRIVATE). Its libraries name unversioned Boost .so files, hence the libboost-*-dev packages.
find_package(ompl 1.5 REQUIRED)
add_library(ge_ompl INTERFACE IMPORTED)
target_include_directories(ge_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ge_ompl INTERFACE ${OMPL_LIBRARIES})

# Scanned cells (scene_capture, PRIVATE). PCL's config needs MPI's C target (through VTK)
# and the C language: ask for MPI first, and for PCL's components we use only.
find_package(MPI REQUIRED COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation
             kdtree search features registration)

# The HTML report's 3-D viewer (app embeds them in every report.html): Debian's three.js.
find_path(GE_THREE_JS_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH REQUIRED)
