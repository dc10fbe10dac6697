# warmstart_planning: what every initializer and every planner is written against (Observation,
# Deadline, InitResult, Initializer, the registry and its plugin loader, guess shapes), and the
# Planner that optimizes an initializer's candidates. Depends on common/ and optimizer/ only.
add_library(warmstart_planning
  guess_shapes.cc
  planner.cc
  registry.cc
)
target_link_libraries(warmstart_planning PUBLIC warmstart_optimizer warmstart_common
                      PRIVATE ${CMAKE_DL_LIBS})
