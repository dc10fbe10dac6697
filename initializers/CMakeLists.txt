add_library(warmstart_initializers
  astar_initializer.cc
  builtin_initializers.cc
  guess_shapes.cc
  multistart_initializer.cc
  ompl_initializer.cc
  planner.cc
  previous_initializer.cc
  registry.cc
  uniform_initializer.cc
)
find_package(ompl REQUIRED)
# `neural` and `neural-raw` need libtorch (warmstart_learning_torch, defined in learning/);
# without it their registry entries exist but are unavailable.
find_package(Torch QUIET)
if(Torch_FOUND)
  target_sources(warmstart_initializers PRIVATE neural_initializer.cc)
  target_link_libraries(warmstart_initializers PRIVATE warmstart_learning_torch)
  set_source_files_properties(neural_initializer.cc PROPERTIES
    COMPILE_DEFINITIONS "WARMSTART_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
else()
  target_sources(warmstart_initializers PRIVATE neural_initializer_unavailable.cc)
endif()
target_link_libraries(warmstart_initializers PUBLIC warmstart_optimizer warmstart_common
                      PRIVATE ${CMAKE_DL_LIBS} ${OMPL_LIBRARIES})
target_include_directories(warmstart_initializers SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
