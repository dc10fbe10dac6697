# An out-of-tree warmstart initializer, built against an installed warmstart:
#   cmake -S examples/initializer-plugin -B build-plugin -DCMAKE_PREFIX_PATH=<warmstart prefix>
#   cmake --build build-plugin
#   warmstart --plugin build-plugin/libclearance_bulge.so list
cmake_minimum_required(VERSION 3.16)
project(clearance_bulge_plugin CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(warmstart REQUIRED)
add_library(clearance_bulge MODULE clearance_bulge.cc)
target_link_libraries(clearance_bulge PRIVATE warmstart::warmstart_planning)
