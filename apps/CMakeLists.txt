find_package(CLI11 REQUIRED)

# The catalogue of built-in initializers, a library of its own so the tests can use it too.
add_library(warmstart_builtin_initializers builtin_initializers.cc)
target_link_libraries(warmstart_builtin_initializers PUBLIC warmstart_initializers
                      warmstart_learning)

# The CLI: main.cc plus one <name>_command.cc per subcommand group.
file(GLOB warmstart_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(warmstart main.cc ${warmstart_app_sources})
target_link_libraries(warmstart PRIVATE CLI11::CLI11 ${CMAKE_DL_LIBS})
foreach(lib warmstart_common warmstart_mapping warmstart_optimizer warmstart_worlds
            warmstart_sensors warmstart_planning warmstart_initializers warmstart_sim
            warmstart_learning warmstart_expert_data warmstart_reports
            warmstart_sweep warmstart_sweep_flights warmstart_stress
            warmstart_builtin_initializers)
  if(TARGET ${lib})
    target_link_libraries(warmstart PRIVATE ${lib})
  endif()
endforeach()
# The network library is opened at run time, not linked (learning/torch_library.h): built with
# the CLI, so that `train` and the neural initializers find it in the build tree.
if(TARGET warmstart_learning_torch)
  target_compile_definitions(warmstart PRIVATE WARMSTART_HAVE_TORCH=1)
  add_dependencies(warmstart warmstart_learning_torch)
endif()
