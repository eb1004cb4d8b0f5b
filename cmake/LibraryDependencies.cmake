# The packages the libraries need wherever they are linked: the project finds them here
# (Dependencies.cmake), and gripper_evalConfig.cmake finds them again in a project that links
# the installed static libraries, whose link lines name these packages' targets.
# ge_find_dependency is find_package(... REQUIRED) in the one and find_dependency in the other.
ge_find_dependency(Eigen3 3.3 NO_MODULE)
ge_find_dependency(yaml-cpp)
ge_find_dependency(assimp)
ge_find_dependency(fcl)
ge_find_dependency(octomap)
ge_find_dependency(Qhull)
ge_find_dependency(SQLite3)
ge_find_dependency(nanoflann)
ge_find_dependency(nlohmann_json 3)
ge_find_dependency(Threads)
ge_find_dependency(NLopt 2.7)

# Bullet ships variables only (CMake's own FindBullet): wrap them in one imported target.
# The single-precision libraries; never mix in the -float64 ones.
ge_find_dependency(Bullet)
find_library(GE_HACD_LIBRARY NAMES HACD REQUIRED)
if(NOT TARGET ge_bullet)
  add_library(ge_bullet INTERFACE IMPORTED)
  target_include_directories(ge_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS}
                                                       ${BULLET_INCLUDE_DIRS}/HACD)
  target_link_libraries(ge_bullet INTERFACE ${GE_HACD_LIBRARY} ${BULLET_LIBRARIES})
endif()

# The study's plots (app) and depth images (scene_capture).
ge_find_dependency(OpenCV 4 COMPONENTS core imgproc imgcodecs)

# OMPL's config gives variables only: wrap them in one imported target (planning links it
# PRIVATE). Its libraries name unversioned Boost .so files, hence the libboost-*-dev packages.
ge_find_dependency(ompl 1.5)
if(NOT TARGET ge_ompl)
  add_library(ge_ompl INTERFACE IMPORTED)
  target_include_directories(ge_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ge_ompl INTERFACE ${OMPL_LIBRARIES})
endif()

# Scanned cells (scene_capture, PRIVATE). PCL's config needs MPI's C target (through VTK)
# and the C language: ask for MPI first, and for PCL's components we use only.
ge_find_dependency(MPI COMPONENTS C)
ge_find_dependency(PCL 1.13 COMPONENTS common io filters sample_consensus segmentation
                   kdtree search features registration)
