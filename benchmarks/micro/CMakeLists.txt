find_package(benchmark REQUIRED)

# warmstart_add_benchmark(NAME source.cc LIBS lib...)
function(warmstart_add_benchmark name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()

warmstart_add_benchmark(optimizer_benchmark optimizer_benchmark.cc
                        LIBS warmstart_initializers warmstart_worlds)
warmstart_add_benchmark(render_benchmark render_benchmark.cc LIBS warmstart_sensors)
warmstart_add_benchmark(collision_world_benchmark collision_world_benchmark.cc
                        LIBS warmstart_worlds)
warmstart_add_benchmark(mesh_benchmark mesh_benchmark.cc LIBS warmstart_worlds)
warmstart_add_benchmark(mapping_benchmark mapping_benchmark.cc LIBS warmstart_mapping)

if(TARGET warmstart_learning_torch)
  warmstart_add_benchmark(neural_benchmark neural_benchmark.cc
                          LIBS warmstart_initializers warmstart_learning_torch)
endif()
warmstart_add_benchmark(flight_benchmark flight_benchmark.cc
                        LIBS warmstart_sim warmstart_builtin_initializers)
