add_library(warmstart_initializers
  astar_initializer.cc
  builtin_initializers.cc
  guess_shapes.cc
  multistart_initializer.cc
  planner.cc
  previous_initializer.cc
  registry.cc
  uniform_initializer.cc
)
target_link_libraries(warmstart_initializers PUBLIC warmstart_optimizer warmstart_common
                      PRIVATE ${CMAKE_DL_LIBS})
