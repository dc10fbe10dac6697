# warmstart_initializers: the classical initializers (uniform, astar, ompl, multistart,
# previous), written against planning/. The network's initializers live in learning/.
add_library(warmstart_initializers
  astar_initializer.cc
  multistart_initializer.cc
  ompl_initializer.cc
  previous_initializer.cc
  uniform_initializer.cc
)
find_package(ompl REQUIRED)
target_link_libraries(warmstart_initializers PUBLIC warmstart_planning warmstart_common
                      PRIVATE ${OMPL_LIBRARIES})
target_include_directories(warmstart_initializers SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
