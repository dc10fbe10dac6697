find_package(CLI11 REQUIRED)

# The catalogue of built-in initializers, a library of its own so the tests can use it too.
add_library(warmstart_builtin_initializers builtin_initializers.cc)
target_link_libraries(warmstart_builtin_initializers PUBLIC warmstart_initializers
                      warmstart_learning)

# The command line as a library (apps/cli.h): one <name>_command.cc per subcommand group and the
# parts of `solve`; the CLI (main.cc) and the Python package (python/) run it.
file(GLOB warmstart_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_library(warmstart_cli cli.cc ${warmstart_app_sources} solve_comparison.cc solve_svg.cc)
target_link_libraries(warmstart_cli PUBLIC CLI11::CLI11 ${CMAKE_DL_LIBS})
# `warmstart --version`: the project version and the git revision, regenerated at every build.
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/warmstart_version.h)
add_custom_target(warmstart_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${version_header} -P ${PROJECT_SOURCE_DIR}/cmake/write_version_header.cmake
  BYPRODUCTS ${version_header} VERBATIM)
add_dependencies(warmstart_cli warmstart_version_header)
target_include_directories(warmstart_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
foreach(lib warmstart_common warmstart_mapping warmstart_optimizer warmstart_worlds
            warmstart_sensors warmstart_planning warmstart_initializers warmstart_sim
            warmstart_learning warmstart_expert_data warmstart_reports
            warmstart_sweep warmstart_sweep_flights warmstart_stress
            warmstart_builtin_initializers)
  if(TARGET ${lib})
    target_link_libraries(warmstart_cli PUBLIC ${lib})
  endif()
endforeach()
# The network library is opened at run time, not linked (learning/torch_library.h): built with
# the CLI, so that `train` and the neural initializers find it in the build tree.
if(TARGET warmstart_learning_torch)
  target_compile_definitions(warmstart_cli PRIVATE WARMSTART_HAVE_TORCH=1)
  add_dependencies(warmstart_cli warmstart_learning_torch)
endif()

add_executable(warmstart main.cc)
target_link_libraries(warmstart PRIVATE warmstart_cli)
# `report --format html` runs scripts/html_report.py from the source tree (or the installed copy).
set_source_files_properties(report_command.cc PROPERTIES COMPILE_DEFINITIONS
                            "WARMSTART_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/html_report.py ${PROJECT_SOURCE_DIR}/scripts/load_runs.py
                 ${PROJECT_SOURCE_DIR}/scripts/report_helpers.py
        DESTINATION share/warmstart/scripts)
# scripts/load_runs.py loads the package's runs.py by its path (source tree or here).
install(FILES ${PROJECT_SOURCE_DIR}/python/warmstart/runs.py
        DESTINATION share/warmstart/python/warmstart)
