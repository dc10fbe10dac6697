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
target_link_libraries(warmstart_initializers PUBLIC warmstart_optimizer warmstart_common
                      PRIVATE ${CMAKE_DL_LIBS} ${OMPL_LIBRARIES})
target_include_directories(warmstart_initializers SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
