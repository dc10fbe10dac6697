# `warmstart stress`: random and degenerate problems through every initializer.
add_library(warmstart_stress stress.cc)
target_link_libraries(warmstart_stress PUBLIC warmstart_initializers warmstart_sim warmstart_worlds
                      warmstart_sensors Threads::Threads)
