# A project outside the tree that uses the installed libraries as their README says
# (tests/install_consumer.cmake builds and runs it).
cmake_minimum_required(VERSION 3.22)
project(install_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gripper_eval 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE ge::pipeline)
