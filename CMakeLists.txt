cmake_minimum_required(VERSION 3.16)
project(warmstart VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WARMSTART_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WARMSTART_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WARMSTART_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

add_compile_options(-Wall -Wextra)
if(WARMSTART_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Module libraries, in dependency order. A folder without a CMakeLists.txt is not built yet.
set(WARMSTART_MODULES common mapping optimizer worlds sensors initializers sim learning reports
    benchmarks/sweep)
foreach(module IN LISTS WARMSTART_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

add_subdirectory(apps)

if(WARMSTART_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WARMSTART_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks/micro)
endif()
