# libFuzzer targets, one per input parser (-DWARMSTART_FUZZ=ON with clang; scripts/fuzz.sh).
# The project libraries are instrumented by the top-level WARMSTART_FUZZ flags
# (-fsanitize=fuzzer-no-link,address,undefined); the targets add libFuzzer itself.

# warmstart_add_fuzzer(NAME LIBS lib... [SOURCES extra.cc...])
function(warmstart_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${name}.cc ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  set_property(GLOBAL APPEND PROPERTY WARMSTART_FUZZERS ${name})
endfunction()

warmstart_add_fuzzer(world_json_fuzzer LIBS warmstart_worlds)
warmstart_add_fuzzer(problem_json_fuzzer LIBS warmstart_worlds warmstart_optimizer)
warmstart_add_fuzzer(sweep_config_fuzzer LIBS warmstart_sweep warmstart_worlds)
# The flight config reader alone (sim/flight_config.cc and the vehicle files whose parameters
# and validators it reads), without the simulator library and the planners (OMPL, libtorch) it
# links; the camera defaults come from warmstart_sensors.
warmstart_add_fuzzer(flight_config_fuzzer
                     SOURCES ${PROJECT_SOURCE_DIR}/sim/flight_config.cc
                             ${PROJECT_SOURCE_DIR}/sim/quadrotor.cc
                             ${PROJECT_SOURCE_DIR}/sim/iris_plant.cc
                             ${PROJECT_SOURCE_DIR}/sim/px4_cascade.cc
                             ${PROJECT_SOURCE_DIR}/sim/dryden_wind.cc
                     LIBS warmstart_sensors warmstart_mapping warmstart_optimizer)
warmstart_add_fuzzer(optimizer_config_fuzzer LIBS warmstart_optimizer)
warmstart_add_fuzzer(sdf_import_fuzzer LIBS warmstart_worlds)
warmstart_add_fuzzer(runs_jsonl_fuzzer LIBS warmstart_reports)
warmstart_add_fuzzer(dataset_fuzzer LIBS warmstart_learning)
# The "model" section of a model card (learning/model_config.cc, no libtorch).
warmstart_add_fuzzer(model_card_fuzzer LIBS warmstart_learning)

get_property(fuzzers GLOBAL PROPERTY WARMSTART_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
