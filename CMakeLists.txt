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
# ThreadSanitizer for the threaded code (scripts/sanitize.sh); not combinable with the above.
option(WARMSTART_TSAN "Build with ThreadSanitizer" OFF)
option(WARMSTART_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WARMSTART_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
# libFuzzer targets of the input parsers (fuzz/, docs/reliability.md). Needs clang
# (CC=clang-14 CXX=clang++-14); instruments every library with ASan + UBSan + coverage.
option(WARMSTART_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

add_compile_options(-Wall -Wextra)
# The sanitizers instrument the ifunc resolvers of target_clones, which run before their runtime
# exists (common/target_clones.h): their builds compile those functions for the baseline only.
if(WARMSTART_SANITIZE OR WARMSTART_TSAN OR WARMSTART_FUZZ)
  add_compile_definitions(WARMSTART_NO_TARGET_CLONES)
endif()
if(WARMSTART_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WARMSTART_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(WARMSTART_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WARMSTART_FUZZ needs clang (configure with CXX=clang++-14)")
  endif()
  # The libraries get coverage instrumentation and the sanitizers; the fuzz targets themselves
  # add -fsanitize=fuzzer (libFuzzer's main) in fuzz/CMakeLists.txt.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Module libraries, bottom layer first (docs/architecture.md; the `layering` test checks that no
# folder includes a header from a folder above it).
set(WARMSTART_MODULES common mapping optimizer reports worlds planning sensors initializers
    learning sim benchmarks/sweep benchmarks/stress benchmarks/expert_data)
foreach(module IN LISTS WARMSTART_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

add_subdirectory(apps)
# The Python package, on top beside apps/ (docs/python.md).
add_subdirectory(python)

# The CMake package plugin authors use: find_package(warmstart) gives
# warmstart::warmstart_planning (the initializer interface, with the optimizer and common types
# it needs), warmstart::warmstart_initializers (the classical initializers, to reuse or extend)
# and the headers under include/warmstart. See docs/adding-an-initializer.md.
include(CMakePackageConfigHelpers)
install(TARGETS warmstart RUNTIME DESTINATION bin)
set(warmstart_exported_targets warmstart_common warmstart_optimizer warmstart_planning
    warmstart_initializers)
install(TARGETS ${warmstart_exported_targets}
        EXPORT warmstartTargets ARCHIVE DESTINATION lib)
install(DIRECTORY common optimizer planning initializers DESTINATION include/warmstart
        FILES_MATCHING PATTERN "*.h")
install(EXPORT warmstartTargets NAMESPACE warmstart:: DESTINATION lib/cmake/warmstart)
configure_package_config_file(cmake/warmstartConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/warmstartConfig.cmake
                              INSTALL_DESTINATION lib/cmake/warmstart)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/warmstartConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/warmstartConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/warmstartConfigVersion.cmake
        DESTINATION lib/cmake/warmstart)

if(WARMSTART_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WARMSTART_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks/micro)
endif()
if(WARMSTART_FUZZ)
  add_subdirectory(fuzz)
endif()
